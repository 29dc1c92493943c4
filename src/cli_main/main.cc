// Entry point of the `decobench` program; all logic lives in src/cli where tests can reach it.
#include <decobench/cli/cli.h>
#include <decobench/dataset/hdf5_util.h>

int main(int argc, char** argv) {
  decobench::dataset::h5::SkipLibraryCloseAtExit();  // before any HDF5 call
  return decobench::cli::Run(argc, argv);
}
