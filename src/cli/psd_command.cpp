// `allan psd`: Welch PSD with frequency averaging of each series, optionally beside a model's PSD.

#include "commands.hpp"
#include "json_output.hpp"
#include "series_input.hpp"

#include <allan/error.hpp>
#include <allan/model_spec.hpp>
#include <allan/models.hpp>
#include <allan/psd.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace allan::cli {
namespace {

struct PsdCommandOptions {
    SeriesOptions series;
    int bins_per_decade = 10;
    std::int64_t segment = 0;
    double max_fill = 0.01;
    bool detrend = false;
    std::string model;
    bool json = false;
};

void run_psd(const PsdCommandOptions& o) {
    if (!(o.max_fill >= 0 && o.max_fill < 1)) throw invalid_argument("--max-fill must lie in [0, 1), got " + std::to_string(o.max_fill));
    const LoadedSeries loaded = load_series(o.series.request(o.series.input()));
    const std::optional<Model> model = o.model.empty() ? std::nullopt : std::optional<Model>(parse_model(o.model));
    PsdOptions options;
    options.segment = o.segment;
    options.bins_per_decade = o.bins_per_decade;
    options.detrend_line = o.detrend;
    options.max_fill = o.max_fill;
    nlohmann::json series = nlohmann::json::array();
    if (!o.json) {
        print_notes("psd", loaded.notes);
        if (loaded.window) std::printf("# %s\n", window_text(*loaded.window).c_str());
    }
    for (const NamedSeries& s : loaded.series) {
        Psd p;
        try {
            p = welch_psd(s.values, loaded.tau0, options);
        } catch (const invalid_argument& e) {
            throw invalid_argument(o.series.input() + ", series " + s.name + ": " + e.what());
        }
        auto model_psd = [&](double f) { return psd(*model, f, loaded.tau0); };
        if (o.json) {
            series.push_back({{"name", s.name}, {"segments", p.segments}, {"skipped", p.skipped},
                              {"segment_length", p.segment_length}, {"requested_length", p.requested_length},
                              {"filled", p.filled}, {"filled_segments", p.filled_segments},
                              {"points", psd_points_json(p, model, loaded.tau0)}});
            continue;
        }
        std::printf("# series %s: %s, tau0 %g s\n", s.name.c_str(), psd_summary(p).c_str(), loaded.tau0);
        std::printf("#       f [Hz]    psd [u^2/Hz]           ci_lo           ci_hi        n%s\n", model ? "       model psd" : "");
        for (const PsdPoint& q : p.points) {
            std::printf("%14.6e  %14.6e  %14.6e  %14.6e  %7lld", q.f, q.psd, q.ci_lo, q.ci_hi, static_cast<long long>(q.n));
            if (model) std::printf("  %14.6e", model_psd(q.f));
            std::printf("\n");
        }
    }
    if (!o.json) return;
    nlohmann::json out = {{"tau0", loaded.tau0}, {"series", series}};
    if (loaded.window) out["window"] = window_json(*loaded.window);
    if (loaded.from_solution) out["notes"] = loaded.notes;
    std::cout << out.dump() << "\n";
}

}  // namespace

void add_psd_command(CLI::App& app) {
    auto o = std::make_shared<PsdCommandOptions>();
    CLI::App* cmd = app.add_subcommand("psd", "Welch power spectral density with frequency averaging");
    add_series_options(*cmd, o->series, {"text series (rate data) or GNSS solution file", /*several_inputs=*/false, /*kind=*/false});
    cmd->add_option("--bins-per-decade", o->bins_per_decade, "frequency-averaging bins per decade (default 10)");
    cmd->add_option("--segment", o->segment, "segment length in samples (default: largest power of two <= N/4)");
    cmd->add_option("--max-fill", o->max_fill,
                    "largest fraction of a segment whose gaps are filled by linear interpolation (default 0.01; 0: none)");
    cmd->add_flag("--detrend", o->detrend, "remove a line per segment instead of the mean");
    cmd->add_option("--model", o->model, "a model SPEC whose PSD to print beside the estimate");
    cmd->add_flag("--json", o->json, "print JSON instead of a table");
    cmd->callback([o] {
        run_psd(*o);
    });
}

}  // namespace allan::cli
