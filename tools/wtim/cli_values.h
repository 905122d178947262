// Parsing of list and range flags, with errors that name the flag and value.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace wtim::cli {

/// "1,2.5,3" -> {1, 2.5, 3}.  Throws std::invalid_argument naming `flag`.
std::vector<double> parse_list(const std::string& flag, const std::string& text);

/// "FROM:TO:STEP" -> FROM, FROM+STEP, ... up to TO inclusive (within 1e-9
/// of a step).  A single number is a one-point range.
std::vector<double> parse_range(const std::string& flag, const std::string& text);

/// A check for a number flag: a finite decimal number, as every text entry
/// point reads them (parse_finite_number).  CLI11's own conversion read
/// "0x40" as 64 and "inf" as infinity.
CLI::Validator finite_number();

/// The same, and >= 0: a noise sigma (0: noise-free).
CLI::Validator non_negative_finite_number();

}  // namespace wtim::cli
