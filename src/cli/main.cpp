// The allan command: turns every failure into one line on stderr and a non-zero exit status.

#include "commands.hpp"

#include <allan/error.hpp>
#include <allan/parallel.hpp>
#include <allan/version.hpp>

#include <CLI/CLI.hpp>

#include <charconv>
#include <cstdint>
#include <exception>
#include <limits>
#include <iostream>
#include <string>
#include <type_traits>

namespace {

// The text of an integer option, checked before CLI11 converts it: CLI11 2.1's strtoull reads "-1" as
// 2^64 − 1 and clamps an overflow to the largest value, and base 0 reads "010" as octal.
template <class Int>
std::string decimal_integer_error(const std::string& text) {
    const char* first = text.data();
    const char* last = first + text.size();
    if (first != last && *first == '+') ++first;
    Int value{};
    const auto [end, ec] = std::from_chars(first, last, value);
    if (ec == std::errc::result_out_of_range)
        return "'" + text + "' is out of range [" + std::to_string(std::numeric_limits<Int>::min()) + ", " +
               std::to_string(std::numeric_limits<Int>::max()) + "]";
    const bool octal_or_hex = last - first > 1 && *first == '0';
    if (first == last || ec != std::errc() || end != last || octal_or_hex)
        return "'" + text + "' is not a " + (std::is_signed_v<Int> ? "decimal integer" : "non-negative decimal integer");
    return "";
}

// Every integer option of every subcommand gets the check above (CLI11 names the option in the error).
void check_integer_options(CLI::App& app) {
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
        for (CLI::Option* option : sub->get_options()) {
            const std::string type = option->get_type_name();
            if (type.rfind("INT", 0) == 0)
                option->check(CLI::Validator(decimal_integer_error<std::int64_t>, ""));
            else if (type.rfind("UINT", 0) == 0)
                option->check(CLI::Validator(decimal_integer_error<std::uint64_t>, ""));
        }
        check_integer_options(*sub);
    }
}

// The largest --threads: parallel.hpp's limit for ALLAN_THREADS, far above any machine's cores.
constexpr unsigned kMostThreads = 4096;

// The global --threads option, taken before or after the subcommand (its subcommands fall through to it) and
// applied with allan::set_threads before the subcommand runs. Results do not depend on it (parallel.hpp).
void add_threads_option(CLI::App& app, unsigned& threads) {
    app.add_option("--threads", threads,
                   "threads for the kernels and the bootstrap and predictive-check replicas, before or after the "
                   "subcommand (default 0: the hardware concurrency, or ALLAN_THREADS); results do not depend on it")
        ->check(CLI::Validator(decimal_integer_error<std::uint64_t>, ""))
        ->check(CLI::Range(0u, kMostThreads));
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {  // each subcommand's --help says so too
        const std::string footer = sub->get_footer();
        sub->footer(footer + (footer.empty() ? "" : "\n") +
                    "--threads N (also before the subcommand): threads to use, 0 = the hardware concurrency (default)");
    }
    app.parse_complete_callback([&threads, &app] {
        if (app.count("--threads") > 0) allan::set_threads(threads);
    });
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"allan: Allan-variance analysis of GNSS positioning errors and other error series"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("allan ") + allan::version(), "print the version and exit");
    app.fallthrough();  // the subcommands made below pass --threads on to the app
    allan::cli::add_analyze_command(app);
    allan::cli::add_dev_command(app);
    allan::cli::add_errors_command(app);
    allan::cli::add_fit_command(app);
    allan::cli::add_imu_command(app);
    allan::cli::add_kalman_command(app);
    allan::cli::add_model_command(app);
    allan::cli::add_psd_command(app);
    allan::cli::add_simulate_command(app);
    check_integer_options(app);
    unsigned threads = 0;
    add_threads_option(app, threads);
    try {
        // CLI11 reports an unknown first word only as "a subcommand is required"; name it instead.
        if (argc > 1 && argv[1][0] != '-') {
            try {
                app.get_subcommand(argv[1]);
            } catch (const CLI::OptionNotFound&) {
                std::cerr << "allan: unknown subcommand '" << argv[1] << "' (see allan --help)\n";
                return 2;
            }
        }
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {  // "allan 0.1.0" on stdout, exit status 0
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "allan: " << e.what() << " (see allan --help)\n";
        return 2;
    } catch (const allan::error& e) {
        std::cerr << "allan: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "allan: internal error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
