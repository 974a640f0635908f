// `allan model`: the Allan deviation of a noise model, total and per term, continuous or for a sampled
// series; `allan simulate`: a series of the model.

#include "commands.hpp"
#include "output_file.hpp"

#include <allan/error.hpp>
#include <allan/io/binary_series.hpp>
#include <allan/io/g17_text.hpp>
#include <allan/model_spec.hpp>
#include <allan/models.hpp>
#include <allan/parallel.hpp>
#include <allan/simulate.hpp>
#include <allan/tau_grid.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <variant>
#include <vector>

#include <unistd.h>

namespace allan::cli {
namespace {

struct ModelOptions {
    std::string spec;
    std::string taus = "octave";
    std::optional<double> tau0;
    std::optional<double> tau_max;
    bool discrete = false;
    bool json = false;
};

double term_avar(const Term& term, const ModelOptions& o, std::int64_t m, double tau) {
    return std::visit([&](const auto& t) { return o.discrete ? avar_discrete(t, m, *o.tau0) : avar(t, tau); }, term);
}

void run_model(const ModelOptions& o) {
    const Model model = parse_model(o.spec);
    if (o.discrete && !o.tau0) throw invalid_argument("--discrete needs --tau0, the sample interval of the series");
    const double tau0 = o.tau0.value_or(1.0);
    if (!(std::isfinite(tau0) && tau0 > 0)) throw invalid_argument("--tau0 must be finite and positive");
    const double tau_max = o.tau_max.value_or(1e5 * tau0);
    if (!(tau_max >= tau0)) throw invalid_argument("--tau-max must be at least --tau0");
    const auto m_max = static_cast<std::int64_t>(std::floor(tau_max / tau0 * (1 + 1e-12)));
    const std::vector<std::int64_t> ms = TauGrid::parse(o.taus, tau0).cluster_sizes(m_max);

    // Every value first, so that a bad argument fails before anything is printed.
    struct Row {
        std::int64_t m;
        double tau, total;
        std::vector<double> parts;
    };
    std::vector<Row> rows;
    for (std::int64_t m : ms) {
        if (m > m_max) continue;  // an explicit list may go beyond --tau-max
        Row row{m, static_cast<double>(m) * tau0, 0.0, {}};
        for (const Term& t : model.terms) row.total += row.parts.emplace_back(term_avar(t, o, m, row.tau));
        rows.push_back(std::move(row));
    }
    if (o.json) {
        nlohmann::json points = nlohmann::json::array();
        for (const Row& row : rows) {
            nlohmann::json terms = nlohmann::json::array();
            for (std::size_t i = 0; i < row.parts.size(); ++i)
                terms.push_back({{"name", term_name(model.terms[i])}, {"avar", row.parts[i]}, {"adev", std::sqrt(row.parts[i])}});
            points.push_back({{"tau", row.tau}, {"m", row.m}, {"avar", row.total}, {"adev", std::sqrt(row.total)}, {"terms", terms}});
        }
        const nlohmann::json out = {{"model", to_string(model)}, {"discrete", o.discrete}, {"tau0", tau0}, {"points", points}};
        std::cout << out.dump() << "\n";
        return;
    }
    std::cout << "# allan model: " << to_string(model);
    if (o.discrete)
        std::printf("  (sampled series, tau0 = %g s)\n", tau0);
    else
        std::printf("  (continuous)\n");
    std::printf("#      tau [s]      adev total");
    for (const Term& t : model.terms) std::printf("  %14s", term_name(t).c_str());
    std::printf("\n");
    for (const Row& row : rows) {
        std::printf("%14.6e  %14.6e", row.tau, std::sqrt(row.total));
        for (double v : row.parts) std::printf("  %14.6e", std::sqrt(v));
        std::printf("\n");
    }
}

struct SimulateOptions {
    std::string spec;
    double tau0 = 0;
    std::int64_t count = 0;
    std::uint64_t seed = 0;
    std::string output;
    std::string format;  // text, f64, f32, npy; empty: from the --output extension, else text
};

// Refuses a --n below 1 or beyond what this machine's memory holds, before anything is allocated.
void check_count(const Model& model, std::int64_t count) {
    if (count < 1) throw invalid_argument("--n (the sample count) must be at least 1, got " + std::to_string(count));
    const double memory = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
    const double needed = simulation_bytes(model, count);
    if (needed > std::min(memory, static_cast<double>(max_simulation_count) * 8.0))
        throw invalid_argument("--n " + std::to_string(count) + ": the series would need about " + format_number(needed / 1e9) +
                               " GB, more than this machine's " + format_number(std::floor(memory / 1e9)) + " GB of memory");
}

// Values [first, last) of y as text, one per line with 17 significant digits (docs/design.md §4; every
// double reads back exactly): printf's %.17g, the bytes of std::to_chars with precision 17, from
// format_g17 (g17_text.hpp), which is several times faster.
void append_text(std::string& out, const Eigen::VectorXd& y, Eigen::Index first, Eigen::Index last) {
    constexpr std::size_t widest = io::g17_max_chars + 1;  // "-1.2345678901234567e-308\n"
    out.resize(static_cast<std::size_t>(last - first) * widest);
    char* p = out.data();
    for (Eigen::Index k = first; k < last; ++k) {
        p = io::format_g17(p, y(k));
        *p++ = '\n';
    }
    out.resize(static_cast<std::size_t>(p - out.data()));
}

void run_simulate(const SimulateOptions& o) {
    const Model model = parse_model(o.spec);
    const io::SeriesFormat format = o.format.empty() ? (o.output.empty() ? io::SeriesFormat::text : io::format_from_extension(o.output))
                                                     : io::parse_series_format(o.format);
    check_count(model, o.count);
    const Eigen::VectorXd y = simulate(model, o.tau0, o.count, o.seed);
    // A file is written through a temporary one beside it, renamed once complete (output_file.hpp).
    std::optional<OutputFile> file;
    if (!o.output.empty()) file.emplace(o.output);
    const auto write = [&](std::string_view bytes) {
        if (file)
            file->write(bytes);
        else
            std::cout.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    };
    // Blocks of a fixed size, formatted a wave at a time on the library's threads and written in order; with
    // more than one thread, a wave is written on a thread of its own while the next one is formatted.
    constexpr Eigen::Index block = 1 << 16;
    constexpr std::int64_t wave = 32;
    std::vector<std::string> chunks[2] = {std::vector<std::string>(wave), std::vector<std::string>(wave)};
    if (format == io::SeriesFormat::npy) write(io::npy_header(y.size(), io::SeriesFormat::f64));
    std::thread writer;
    std::exception_ptr write_failure;
    const auto finish_writing = [&] {
        if (writer.joinable()) writer.join();
        if (write_failure) std::rethrow_exception(write_failure);
    };
    try {
        for (Eigen::Index at = 0, w = 0; at < y.size(); at += block * wave, ++w) {
            const std::int64_t blocks = std::min<std::int64_t>(wave, (y.size() - at + block - 1) / block);
            std::vector<std::string>& wave_chunks = chunks[w % 2];  // the other buffer may be being written
            allan::parallel_for(blocks, [&](std::int64_t b) {
                const Eigen::Index first = at + b * block, last = std::min(y.size(), first + block);
                std::string& chunk = wave_chunks[static_cast<std::size_t>(b)];
                if (format == io::SeriesFormat::text) {
                    append_text(chunk, y, first, last);
                } else {
                    chunk.clear();
                    io::append_binary_values(chunk, y.data() + first, static_cast<std::size_t>(last - first),
                                             format == io::SeriesFormat::f32 ? io::SeriesFormat::f32 : io::SeriesFormat::f64);
                }
            });
            const auto write_wave = [&write, &wave_chunks, &write_failure, blocks] {
                try {
                    for (std::int64_t b = 0; b < blocks; ++b) write(wave_chunks[static_cast<std::size_t>(b)]);
                } catch (...) {
                    write_failure = std::current_exception();
                }
            };
            finish_writing();  // the previous wave, from the other buffer
            if (allan::threads() > 1)
                writer = std::thread(write_wave);
            else
                write_wave();
        }
        finish_writing();
    } catch (...) {
        if (writer.joinable()) writer.join();
        throw;
    }
    if (file) {
        file->commit();
        return;
    }
    std::cout.flush();
    if (!std::cout) throw invalid_argument("standard output: write failed");
}

}  // namespace

void add_model_command(CLI::App& app) {
    auto o = std::make_shared<ModelOptions>();
    CLI::App* cmd = app.add_subcommand("model", "Allan deviation of a noise model, total and per term");
    cmd->add_option("--model", o->spec, "model SPEC, e.g. 'white(N=3.9e-3) + gm(tc=175.4, sigma=9.1e-3)'")->required();
    cmd->add_option("--taus", o->taus, "cluster sizes m (tau = m*tau0): octave, decade, all, per-decade:K, m1,m2,... or times in seconds 10s,100s (whole multiples of tau0)");
    cmd->add_option("--tau0", o->tau0, "sample interval in seconds (default 1)");
    cmd->add_option("--tau-max", o->tau_max, "largest tau in seconds (default 1e5*tau0)");
    cmd->add_flag("--discrete", o->discrete, "exact curve of the sampled series at --tau0 (flicker: the Kasdin-Walter process allan simulate makes)");
    cmd->add_flag("--json", o->json, "print JSON instead of a table");
    cmd->callback([o] { run_model(*o); });
}

void add_simulate_command(CLI::App& app) {
    auto o = std::make_shared<SimulateOptions>();
    CLI::App* cmd = app.add_subcommand("simulate", "a simulated series of a noise model, one value per line");
    cmd->add_option("--model", o->spec, "model SPEC")->required();
    cmd->add_option("--tau0", o->tau0, "sample interval in seconds")->required();
    cmd->add_option("--n", o->count, "number of samples")->required();
    cmd->add_option("--seed", o->seed, "seed of the random streams (the same seed gives the same series)")->required();
    cmd->add_option("--output", o->output, "file to write (default: standard output)");
    cmd->add_option("--format", o->format,
                    "text (one value per line, 17 significant digits), f64 or f32 (raw little-endian values) or npy "
                    "(NumPy float64); default: from the --output extension (.f64, .f32, .npy), else text")
        ->check(CLI::IsMember({"text", "f64", "f32", "npy"}));
    cmd->callback([o] { run_simulate(*o); });
}

}  // namespace allan::cli
