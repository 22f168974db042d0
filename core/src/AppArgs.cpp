// Command-line handling shared by the apps (see AppArgs.hpp).
#include "packfoam/core/AppArgs.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/core/Memory.hpp"

#include <cctype>
#include <iostream>
#include <new>
#include <vector>

namespace packfoam {

std::filesystem::path CaseOptions::dictPath(const std::string& defaultDict) const
{
    return dict.empty() ? caseDir / "system" / defaultDict : dict;
}

void addCaseOptions(CLI::App& app, CaseOptions& options)
{
    app.add_option("--case", options.caseDir, "case folder (default: the current folder)");
    app.add_option("--dict", options.dict, "dictionary to read instead of <case>/system/<default>");
}

int runApp(CLI::App& app, int argc, char** argv, const std::function<void()>& body)
{
    // OpenFOAM spells long options with one dash (-case, -help); CLI11 wants two.
    std::vector<std::string> args;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a.size() > 2 && a[0] == '-' && a[1] != '-' && std::isalpha(static_cast<unsigned char>(a[1])))
            a = "-" + a;
        args.push_back(a);
    }
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    try {
        app.parse(reversed);
    } catch (const CLI::CallForHelp&) {
        std::cout << app.help();
        return 0;
    } catch (const CLI::ParseError& e) {
        std::cerr << app.get_name() << ": " << e.what() << "\n(run '" << app.get_name() << " -help' for usage)\n";
        return 2;
    }
    try {
        body();
        return 0;
    } catch (const std::exception&) {
        const AppFailure failure = describeFailure(app.get_name(), std::current_exception());
        std::cerr << failure.message << '\n';
        return failure.exitCode;
    }
}

AppFailure describeFailure(const std::string& appName, const std::exception_ptr& error)
{
    try {
        std::rethrow_exception(error);
    } catch (const Error& e) {
        return {"Error: " + std::string(e.what()), 1};
    } catch (const std::bad_alloc&) {
        // The apps estimate their memory before they allocate (Memory.hpp); this is what escaped it.
        return {"Error: " + appName + ": out of memory after reaching " + formatBytes(peakResidentBytes()) +
                    " resident; lower the resolution (or background, surfaceLevel), use precision float, or run on a "
                    "machine with more memory.",
                1};
    } catch (const std::exception& e) {
        return {"Error: " + appName + ": unexpected failure: " + e.what(), 1};
    }
}

} // namespace packfoam
