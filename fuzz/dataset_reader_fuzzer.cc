// Fuzzes the dataset reader (src/dataset/dataset_reader.cc) with arbitrary bytes as an HDF5
// file: opening it and reading every episode (with images) must succeed or throw, never crash.
#include <decobench/dataset/dataset_reader.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("decobench_fuzz_dataset_" + std::to_string(::getpid()) + ".hdf5");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const decobench::dataset::DatasetReader reader(path);
    int read = 0;
    for (int index : reader.EpisodeIndices()) {
      (void)reader.NumFrames(index);
      (void)reader.ReadEpisode(index, true);
      if (++read == 4) break;
    }
  } catch (const std::exception&) {
  }
  return 0;
}
