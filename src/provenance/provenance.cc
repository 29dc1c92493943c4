#include <decobench/provenance/provenance.h>
#include <fmt/format.h>
#include <openssl/evp.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace decobench::provenance {
namespace {

std::string Hex(const unsigned char* bytes, unsigned int size) {
  static const char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * size);
  for (unsigned int i = 0; i < size; ++i) {
    out += kDigits[bytes[i] >> 4];
    out += kDigits[bytes[i] & 15];
  }
  return out;
}

std::string Show(const Config& value) {
  if (value.is_string()) return "'" + value.get<std::string>() + "'";
  return value.dump();
}

}  // namespace

std::string Sha256Hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &size, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed (OpenSSL)");
  }
  return Hex(digest, size);
}

std::string FileSha256(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read it to hash it", file.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return "sha256:" + Sha256Hex(buffer.str());
}

std::optional<Difference> FirstDifference(const Config& existing, const Config& current) {
  for (auto it = existing.begin(); it != existing.end(); ++it) {
    auto other = current.find(it.key());
    if (other == current.end()) return Difference{it.key(), Show(it.value()), "(absent)"};
    if (it.value().is_object() && other->is_object()) {
      if (std::optional<Difference> d = FirstDifference(it.value(), *other)) {
        d->field = it.key() + "." + d->field;
        return d;
      }
    } else if (it.value() != *other) {
      return Difference{it.key(), Show(it.value()), Show(*other)};
    }
  }
  for (auto it = current.begin(); it != current.end(); ++it) {
    if (!existing.contains(it.key())) return Difference{it.key(), "(absent)", Show(it.value())};
  }
  return std::nullopt;
}

std::string DescribeDifference(const Difference& d) {
  return fmt::format("'{}' differs: the existing data has {}, this run has {}", d.field, d.expected,
                     d.actual);
}

std::string ConfigId(const Config& config) { return Sha256Hex(config.dump()).substr(0, 16); }

}  // namespace decobench::provenance
