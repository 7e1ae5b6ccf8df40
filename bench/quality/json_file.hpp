#pragma once
// Reading and writing the benchmarks' JSON and text files, with errors as values.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/expected.hpp"

namespace pem::bench {

Expected<nlohmann::json> read_json(const std::filesystem::path& path);
Status write_text(const std::filesystem::path& path, const std::string& text);
// A number, or null where it is NaN or infinite (JSON has neither).
nlohmann::json finite_or_null(double v);

}  // namespace pem::bench
