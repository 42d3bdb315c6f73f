#include "sim/internal/dataset_checksum.h"

#include <xxhash.h>

#include <cstdio>
#include <new>
#include <stdexcept>

namespace handloop::sim::internal {
namespace {

std::string HexOf(XXH64_hash_t hash) {
  char text[32];
  std::snprintf(text, sizeof text, "%s:%016llx", kDatasetChecksumKey,
                static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace

std::string DatasetChecksum(const std::string& bytes) {
  return HexOf(XXH3_64bits(bytes.data(), bytes.size()));
}

struct DatasetChecksumStream::State {
  XXH3_state_t* xxh3 = XXH3_createState();
  ~State() { XXH3_freeState(xxh3); }
};

DatasetChecksumStream::DatasetChecksumStream() : state_(std::make_unique<State>()) {
  if (state_->xxh3 == nullptr || XXH3_64bits_reset(state_->xxh3) != XXH_OK) throw std::bad_alloc();
}

DatasetChecksumStream::~DatasetChecksumStream() = default;

void DatasetChecksumStream::Text(const std::string& text) {
  // XXH_ERROR only for a null state or a null input with a length, neither possible here.
  if (XXH3_64bits_update(state_->xxh3, text.c_str(), text.size() + 1) != XXH_OK) {
    throw std::logic_error("XXH3_64bits_update failed");
  }
}

std::string DatasetChecksumStream::Hex() const { return HexOf(XXH3_64bits_digest(state_->xxh3)); }

}  // namespace handloop::sim::internal
