// JSON summaries written atomically; NaN and Inf are refused, never written as results.
#include "packfoam/core/Json.hpp"

#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Error.hpp"

#include <cmath>

namespace packfoam {

namespace {
void checkFinite(const Json& v, const std::string& path)
{
    if (v.is_number_float() && !std::isfinite(v.get<double>()))
        throw NumericalError("refusing to write a non-finite number at " + path);
    if (v.is_object())
        for (auto it = v.begin(); it != v.end(); ++it) checkFinite(it.value(), path + "." + it.key());
    if (v.is_array())
        for (std::size_t i = 0; i < v.size(); ++i) checkFinite(v[i], path + "[" + std::to_string(i) + "]");
}
} // namespace

void writeJson(const std::filesystem::path& file, const Json& value)
{
    checkFinite(value, file.filename().string());
    writeTextFile(file, value.dump(2) + "\n");
}

Json readJson(const std::filesystem::path& file)
{
    const std::string text = readTextFile(file);
    try {
        return Json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(file.string() + ": not valid JSON: " + e.what());
    }
}

} // namespace packfoam
