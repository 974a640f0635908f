// The allan command: turns every failure into one line on stderr and a non-zero exit status.

#include "commands.hpp"

#include <allan/error.hpp>

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
    CLI::App app{"allan: Allan-variance analysis of GNSS positioning errors and other error series"};
    app.require_subcommand(1);
    allan::cli::add_analyze_command(app);
    allan::cli::add_dev_command(app);
    allan::cli::add_errors_command(app);
    allan::cli::add_fit_command(app);
    allan::cli::add_kalman_command(app);
    allan::cli::add_model_command(app);
    allan::cli::add_psd_command(app);
    allan::cli::add_simulate_command(app);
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
