// Where a result came from, in every JSON output and report: the version and
// commit of the program, the SHA-256 of the config and data files it read,
// and the seed of anything random (docs/interfaces.md, "provenance").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wtim {

/// "0.1.0 (commit 86f8549a1b2c)", what every tool's --version prints.
std::string version_string();

/// The SHA-256 of a file's bytes as 64 hex digits, or nullopt when the file
/// cannot be read (a path such as "-" or a pipe that was consumed).
std::optional<std::string> sha256_of_file(const std::string& path);

struct ProvenanceInputs {
  std::string config_path;             ///< empty: no config file (the embedded default)
  std::vector<std::string> data_paths;  ///< every data file read, in order
  std::optional<unsigned long long> seed;
};

/// {"version", "commit", "config": {"path", "sha256"} | null,
///  "data": [{"path", "sha256"}, ...], "seed": n | null}.  A sha256 is null
/// when the file could not be read again.
nlohmann::json provenance_json(const ProvenanceInputs& in);

}  // namespace wtim
