// The command line shared by every app: -case DIR, -dict FILE, -help (OpenFOAM style;
// --case, --dict and --help work too), exit codes 0 ok / 1 failure / 2 usage, and the one
// place where packFoam's exceptions are caught and printed.
#pragma once

#include <CLI/CLI.hpp>

#include <exception>
#include <filesystem>
#include <functional>
#include <string>

namespace packfoam {

struct CaseOptions {
    std::filesystem::path caseDir = ".";
    std::filesystem::path dict; ///< as given by -dict; empty = system/<defaultDict>

    /// The dictionary to read: -dict FILE (relative to the working folder) or DIR/system/<name>.
    std::filesystem::path dictPath(const std::string& defaultDict) const;
};

/// Adds -case and -dict to `app`.
void addCaseOptions(CLI::App& app, CaseOptions& options);

/// Parses the command line into `app` (after rewriting OpenFOAM-style "-case" to "--case"),
/// then runs `body`. Returns the exit code: 0, 1 when body throws (message on stderr as
/// "Error: ..."), 2 for a usage error.
int runApp(CLI::App& app, int argc, char** argv, const std::function<void()>& body);

/// What runApp prints for an exception that escaped the body of app `appName` (one or more
/// lines, the first "Error: ...", no final newline) and the exit code it returns for it.
struct AppFailure {
    std::string message;
    int exitCode = 1;
};
/// `error`: an Error, std::bad_alloc or other std::exception; anything else is rethrown.
AppFailure describeFailure(const std::string& appName, const std::exception_ptr& error);

} // namespace packfoam
