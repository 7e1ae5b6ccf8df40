#pragma once
// The decomposition's result files: decomposition.json and decomposition.md.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/expected.hpp"
#include "decomposition.hpp"
#include "run_info.hpp"

namespace pem::bench {

nlohmann::json decomposition_json(const RunInfo& info, const std::vector<Decomposition>& rows,
                                  const DecompositionOptions& options);
std::string decomposition_markdown(const RunInfo& info, const std::vector<Decomposition>& rows,
                                   const DecompositionOptions& options);
// OUT/decomposition.json and OUT/decomposition.md.
Status write_decomposition(const RunInfo& info, const std::vector<Decomposition>& rows,
                           const DecompositionOptions& options, const std::filesystem::path& out);

}  // namespace pem::bench
