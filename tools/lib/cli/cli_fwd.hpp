// CLI11's classes as the programs' shared headers name them (references and pointers only), so
// that a header declaring a flag adder does not bring CLI11 into every file that includes it;
// the files that build a command line include <CLI/CLI.hpp> themselves.
#pragma once

namespace CLI {
class App;
class Option;
class Validator;
}  // namespace CLI
