// Numeric command-line options with a documented range (docs/cli_ranges.md): the value is
// checked when parsed, before any conversion (so "-5" never wraps into a huge unsigned seed),
// and a bad one is refused in plain words: "--rate 1e9: must be a number from 0.1 to 500 (Hz:
// the physics runs at 500 Hz)".
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

namespace decobench::cli {

// The allowed values of an option: [min, max], integer or real, with a short reason or unit.
struct Bounds {
  double min = 0.0;
  double max = 0.0;
  bool integer = true;
  std::string unit;  // shown after the range, e.g. "Hz", "keyframes"
};

// "" when `text` is a number within `bounds`, else why not (without the option's name).
std::string CheckBounded(const std::string& text, const Bounds& bounds);

// "from 0 to 64 keyframes" (used in --help and in the errors).
std::string DescribeBounds(const Bounds& bounds);

// Adds `name` to `app` bound to `value`, checked against `bounds`; the help text gets the range.
template <typename T>
CLI::Option* AddBounded(CLI::App* app, const std::string& name, T& value,
                        const std::string& description, const Bounds& bounds) {
  CLI::Option* option =
      app->add_option(name, value, description + " [" + DescribeBounds(bounds) + "]");
  option->check(CLI::Validator(
      [bounds, name](std::string& text) {
        const std::string why = CheckBounded(text, bounds);
        // CLI11 prefixes the option's name; the value follows it as the user typed it.
        return why.empty() ? why : "'" + text + "' " + why;
      },
      "", "bounded"));
  return option;
}

}  // namespace decobench::cli
