// Entry point of the `decobench` program; all logic lives in src/cli where tests can reach it.
#include <decobench/cli/cli.h>

int main(int argc, char** argv) { return decobench::cli::Run(argc, argv); }
