// The dataset manifest's file checksums (sim/dataset_writer.h): XXH3 64 (Debian's
// libxxhash), which reads a 230 KB item at memory speed. The earlier FNV-1a 64 cost
// 0.13 ms of an item's 3.4 ms of CPU (sim/DATASET.md).
#ifndef HANDLOOP_SIM_INTERNAL_DATASET_CHECKSUM_H_
#define HANDLOOP_SIM_INTERNAL_DATASET_CHECKSUM_H_

#include <memory>
#include <string>

namespace handloop::sim::internal {

// The manifest's key for a file's checksum, and its values' prefix.
inline constexpr const char* kDatasetChecksumKey = "xxh3";

// "xxh3:" and the 16 lowercase hex digits of XXH3_64bits(bytes) (seed 0), as
// `xxhsum -H3` prints them.
std::string DatasetChecksum(const std::string& bytes);

// XXH3 64 over a sequence of texts, each with its terminating NUL: the dataset's
// checksum over its items' file checksums, in item order.
class DatasetChecksumStream {
 public:
  DatasetChecksumStream();
  ~DatasetChecksumStream();
  DatasetChecksumStream(const DatasetChecksumStream&) = delete;
  DatasetChecksumStream& operator=(const DatasetChecksumStream&) = delete;

  void Text(const std::string& text);
  // "xxh3:" and 16 hex digits of everything added so far.
  std::string Hex() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_DATASET_CHECKSUM_H_
