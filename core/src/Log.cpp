// Console output and the Progress meter.
#include "packfoam/core/Log.hpp"

#include <cstdio>
#include <iostream>

namespace packfoam {

namespace {
bool quiet = false;
}

void setQuiet(bool q) { quiet = q; }

void info(std::string_view line)
{
    if (!quiet) std::cout << line << '\n' << std::flush;
}

void warning(std::string_view line) { std::cerr << "Warning: " << line << '\n' << std::flush; }

std::string formatNumber(double value, int digits)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, value);
    return buf;
}

Progress::Progress(std::string label, std::uint64_t total, double intervalSeconds)
    : label_(std::move(label)), total_(total), interval_(intervalSeconds), start_(Clock::now()), last_(start_)
{
}

double Progress::elapsedSeconds() const
{
    return std::chrono::duration<double>(Clock::now() - start_).count();
}

void Progress::report(std::uint64_t done, std::string_view extra)
{
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_).count() < interval_) return;
    last_ = now;
    const double t = elapsedSeconds();
    std::string line = label_ + ": " + std::to_string(done);
    if (total_ > 0) {
        line += "/" + std::to_string(total_) + " (" + formatNumber(100.0 * double(done) / double(total_), 3) + " %)";
        if (done > 0 && done < total_)
            line += ", " + formatNumber(t * double(total_ - done) / double(done), 3) + " s left";
    }
    if (!extra.empty()) line += ", " + std::string(extra);
    info(line);
}

void Progress::finish(std::string_view extra)
{
    std::string line = label_ + ": done in " + formatNumber(elapsedSeconds(), 3) + " s";
    if (!extra.empty()) line += ", " + std::string(extra);
    info(line);
}

} // namespace packfoam
