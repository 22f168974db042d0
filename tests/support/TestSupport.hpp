// Helpers that several test files share: scratch folders and the message of an expected error.
#pragma once

#include <unistd.h>

#include <exception>
#include <filesystem>
#include <string>

namespace packfoam::test {

/// An empty folder in the temporary directory, named after `name` and this process (so that
/// test programs run in parallel do not share it); emptied if it was there.
inline std::filesystem::path freshDir(const std::string& name)
{
    const auto d = std::filesystem::temp_directory_path() / ("packfoam-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

/// A path for `file` in a folder of this process named after `folder` (created, not emptied).
inline std::filesystem::path scratchFile(const std::string& folder, const std::string& file)
{
    const auto d = std::filesystem::temp_directory_path() / ("packfoam-" + folder + "-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d / file;
}

/// The message of the E that f throws, or "no error" if it throws nothing.
template <class E, class F>
std::string errorOf(F&& f)
{
    try {
        f();
    } catch (const E& e) {
        return e.what();
    }
    return "no error";
}

} // namespace packfoam::test
