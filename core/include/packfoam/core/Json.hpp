// JSON summaries (report.json, permeability.json) through nlohmann-json, written atomically.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

namespace packfoam {

using Json = nlohmann::ordered_json;

/// Writes `value` indented by two spaces, atomically. Non-finite numbers are refused
/// (NumericalError): a NaN is never written out as a result.
void writeJson(const std::filesystem::path& file, const Json& value);

/// Reads a JSON file; throws InputError naming the file and the parser's message.
Json readJson(const std::filesystem::path& file);

} // namespace packfoam
