#include "sim/dataset_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "sim/hand_pose.h"
#include "sim/input_error.h"
#include "sim/internal/dataset_checksum.h"
#include "sim/internal/json_lines.h"
#include "sim/internal/png_writer.h"

namespace handloop::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string ItemName(std::uint64_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%08llu", static_cast<unsigned long long>(index));
  return name;
}

std::string Checksum(const std::string& bytes) { return internal::DatasetChecksum(bytes); }

// A file written to a temporary sibling and renamed onto path by Rename: path is
// whole or absent. Without a Rename the temporary file is removed.
class AtomicFile {
 public:
  explicit AtomicFile(const fs::path& path)
      : path_(path),
        partial_(path.parent_path() /
                 ("." + path.filename().string() + ".partial-" + std::to_string(getpid()))) {
    // POSIX calls rather than an ofstream: the same system calls without its setup.
    file_ = ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (file_ < 0) throw InputError("cannot write " + partial_.string());
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() {
    if (file_ >= 0) ::close(file_);
    if (!renamed_) {
      std::error_code ignored;
      fs::remove(partial_, ignored);
    }
  }

  // Gathered into a buffer: finalizing appends two short texts an item.
  void Append(const std::string& bytes) {
    if (buffer_.size() + bytes.size() > kBufferBytes) Flush();
    if (bytes.size() >= kBufferBytes) {
      WriteAll(bytes);  // the buffer was flushed above
    } else {
      buffer_ += bytes;
    }
  }

  // Written at once, after what was appended.
  void Write(const std::string& bytes) {
    Flush();
    WriteAll(bytes);
  }

  // Flushes and closes the temporary file; call before Rename to rename several
  // files only once all of them are written.
  void Close() {
    if (file_ < 0) return;
    Flush();
    const int file = file_;
    file_ = -1;
    if (::close(file) != 0) throw InputError("cannot write " + partial_.string());
  }

  void Rename() {
    Close();
    std::error_code error;
    fs::rename(partial_, path_, error);
    if (error) throw InputError("cannot write " + path_.string());
    renamed_ = true;
  }

 private:
  static constexpr size_t kBufferBytes = 64 * 1024;

  void Flush() {
    WriteAll(buffer_);
    buffer_.clear();
  }

  void WriteAll(const std::string& bytes) {
    size_t written = 0;
    while (written < bytes.size()) {
      const ssize_t n = ::write(file_, bytes.data() + written, bytes.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw InputError("cannot write " + partial_.string());
      written += static_cast<size_t>(n);
    }
  }

  fs::path path_, partial_;
  std::string buffer_;
  int file_ = -1;
  bool renamed_ = false;
};

void WriteAtomically(const fs::path& path, const std::string& bytes) {
  AtomicFile file(path);
  file.Write(bytes);
  file.Rename();
}

// sensor: SensorProfileJson(config.sensor), parsed once per job.
json AnnotationJson(const DatasetConfig& config, const json& sensor, const DatasetItem& item) {
  const DatasetShape& shape = config.shapes[item.sample.shape];
  json dofs = json::object();
  for (int dof = 0; dof < kNumDofs; ++dof) {
    dofs[std::string(GetDofInfo(dof).name)] = item.sample.scene.hand_pose.dofs[dof];
  }
  json camera = json::array(), pixels = json::array();
  for (int k = 0; k < kNumKeypoints; ++k) {
    const Eigen::Vector3d& p = item.truth.keypoints_camera[k];
    camera.push_back({p.x(), p.y(), p.z()});
    pixels.push_back({item.truth.keypoints_pixels[k].x(), item.truth.keypoints_pixels[k].y()});
  }
  const CameraIntrinsics& in = config.intrinsics;
  const std::string name = ItemName(item.index);
  return {
      {"item", item.index},
      {"depth", "depth/" + name + ".png"},
      {"labels", "labels/" + name + ".png"},
      {"shape", shape.keys},
      {"side", item.sample.side == Side::kLeft ? "left" : "right"},
      {"view", item.sample.egocentric ? "egocentric" : "desktop"},
      {"pose", dofs},
      {"keypoints_camera_mm", camera},
      {"keypoints_pixels", pixels},
      {"intrinsics",
       {{"width", in.width},
        {"height", in.height},
        {"fx", in.fx},
        {"fy", in.fy},
        {"cx", in.cx},
        {"cy", in.cy}}},
      {"camera_from_world", json::array({{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}})},
      {"sensor", sensor},
      {"units", "mm, rad; keypoints in the common 21-point order; world = camera frame"}};
}

// A directory's dataset.json, refused when it is not JSON or its manifests carry
// another checksum than this build's.
json ReadIdentity(const fs::path& file) {
  json identity;
  try {
    identity = json::parse(internal::ReadWholeFile(file));
  } catch (const json::exception& error) {
    throw InputError(file.string() + ": not JSON: " + error.what());
  }
  if (!identity.is_object()) throw InputError(file.string() + ": not a dataset's identity");
  const auto checksums = identity.find("checksums");
  if (checksums == identity.end()) {
    throw InputError(file.string() +
                     ": a dataset made by an earlier handloop, whose manifests carry FNV-1a "
                     "checksums (this one reads \"" +
                     std::string(internal::kDatasetChecksumKey) +
                     "\"); regenerate it into a new --out");
  }
  if (*checksums != internal::kDatasetChecksumKey) {
    throw InputError(file.string() + ": a dataset whose manifests carry " + checksums->dump() +
                     " checksums, which this handloop does not read (it reads \"" +
                     internal::kDatasetChecksumKey + "\"); use a new --out");
  }
  return identity;
}

// The dataset's identity in its directory; a second job must match it.
void ClaimDirectory(const DatasetJob& job, const DatasetConfig& config) {
  fs::create_directories(job.out);
  const fs::path file = job.out / "dataset.json";
  const json identity = {{"count", job.count},
                         {"seed", config.seed},
                         {"config", config.text},
                         {"checksums", internal::kDatasetChecksumKey}};
  if (!fs::exists(file)) WriteAtomically(file, identity.dump(2) + "\n");
  const json existing = ReadIdentity(file);
  if (existing != identity) {
    throw InputError(file.string() + ": '" + job.out.string() +
                     "' holds a dataset of another config or count (count " +
                     existing.value("count", json()).dump() + "); use a new --out");
  }
}

fs::path ManifestPath(const fs::path& dir, int index, int count) {
  return dir / "manifest" /
         ("shard-" + std::to_string(index) + "-of-" + std::to_string(count) + ".jsonl");
}

// Items a shard manifest lists. A last line cut short by a kill is dropped (and the
// file truncated to the lines before it).
std::map<std::uint64_t, json> ReadManifest(const fs::path& file, bool repair) {
  std::map<std::uint64_t, json> items;
  if (!fs::exists(file)) return items;
  const std::string text = internal::ReadWholeFile(file);
  size_t start = 0, good_end = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    if (end == std::string::npos) break;  // no newline: torn
    try {
      json line = json::parse(text.substr(start, end - start));
      const std::uint64_t index = line.at("item").get<std::uint64_t>();
      items[index] = std::move(line);
    } catch (const json::exception&) {
      throw InputError(file.string() + ": a damaged line in the middle (byte " +
                       std::to_string(start) + ")");
    }
    start = good_end = end + 1;
  }
  if (good_end != text.size() && repair) fs::resize_file(file, good_end);
  return items;
}

// Temporary files of runs killed mid-write (".NAME.partial-PID"). Only once every
// item is listed: before that another shard, perhaps on another machine, may be
// writing its own.
void RemoveStrayTemporaries(const fs::path& dir) {
  const auto remove_in = [](const fs::path& folder) {
    std::error_code error;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
      const std::string name = entry.path().filename().string();
      if (entry.is_regular_file() && name.rfind('.', 0) == 0 &&
          name.find(".partial-") != std::string::npos) {
        std::error_code ignored;
        fs::remove(entry.path(), ignored);
      }
    }
  };
  remove_in(dir);
  std::error_code error;
  for (const fs::directory_entry& folder : fs::directory_iterator(dir, error)) {
    if (folder.is_directory()) remove_in(folder.path());
  }
}

}  // namespace

DatasetJobResult RunDatasetJob(const DatasetGenerator& generator, const DatasetJob& job) {
  const auto start = std::chrono::steady_clock::now();
  const DatasetConfig& config = generator.config();
  if (job.shard_count < 1 || job.shard_index < 1 || job.shard_index > job.shard_count) {
    throw InputError("--shard " + std::to_string(job.shard_index) + "/" +
                     std::to_string(job.shard_count) + ": needs 1 <= K <= N");
  }
  ClaimDirectory(job, config);
  for (const char* folder : {"depth", "labels", "annotations", "manifest"}) {
    fs::create_directories(job.out / folder);
  }
  if (job.write_extra) fs::create_directories(job.out / job.extra_folder);
  const fs::path manifest_path = ManifestPath(job.out, job.shard_index, job.shard_count);
  const std::map<std::uint64_t, json> done = ReadManifest(manifest_path, /*repair=*/true);

  std::vector<std::uint64_t> todo;
  DatasetJobResult result;
  for (std::uint64_t i = job.shard_index - 1; i < job.count; i += job.shard_count) {
    ++result.shard_items;
    if (done.count(i)) {
      ++result.found;
    } else {
      todo.push_back(i);
    }
  }
  const int manifest = ::open(manifest_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (manifest < 0) throw InputError("cannot write " + manifest_path.string());
  std::mutex mutex;
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::uint64_t finished = 0;
  const json sensor = json::parse(SensorProfileJson(config.sensor));
  auto work = [&] {
    DatasetGenerator::Worker worker = generator.MakeWorker();
    DatasetItem item;
    std::string depth, labels;  // PNG bytes, their memory reused from item to item
    while (!stop) {
      const size_t slot = next++;
      if (slot >= todo.size()) return;
      try {
        worker.Make(todo[slot], &item);
        const std::string name = ItemName(item.index);
        internal::EncodePng(item.depth, job.png_compression, &depth);
        internal::EncodePng(item.labels, job.png_compression, &labels);
        const std::string annotation = AnnotationJson(config, sensor, item).dump() + "\n";
        WriteAtomically(job.out / "depth" / (name + ".png"), depth);
        WriteAtomically(job.out / "labels" / (name + ".png"), labels);
        WriteAtomically(job.out / "annotations" / (name + ".json"), annotation);
        json line = {{"item", item.index},
                     {"depth",
                      {{"path", "depth/" + name + ".png"},
                       {internal::kDatasetChecksumKey, Checksum(depth)}}},
                     {"labels",
                      {{"path", "labels/" + name + ".png"},
                       {internal::kDatasetChecksumKey, Checksum(labels)}}},
                     {"annotation",
                      {{"path", "annotations/" + name + ".json"},
                       {internal::kDatasetChecksumKey, Checksum(annotation)}}}};
        if (job.write_extra) {
          const fs::path extra = job.out / job.extra_folder / (name + job.extra_extension);
          job.write_extra(item, extra);
          line[job.extra_folder] = {
              {"path", job.extra_folder + "/" + name + job.extra_extension},
              {internal::kDatasetChecksumKey, Checksum(internal::ReadWholeFile(extra))}};
        }
        const std::string text = line.dump() + "\n";
        std::lock_guard<std::mutex> lock(mutex);
        // One write per line: a kill leaves the line whole or absent (or, at worst on
        // a full disk, torn at the end, which a resumed run drops).
        if (::write(manifest, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
          throw InputError("cannot append to " + manifest_path.string());
        }
        ++result.made;
        ++finished;
        if (job.progress) job.progress(finished, todo.size());
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::max(1, job.threads); ++t) threads.emplace_back(work);
  work();
  for (std::thread& thread : threads) thread.join();
  ::close(manifest);
  if (failure) std::rethrow_exception(failure);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

DatasetSummary FinalizeDataset(const fs::path& dir, bool verify_files) {
  const fs::path identity_file = dir / "dataset.json";
  if (!fs::is_regular_file(identity_file)) {
    throw InputError("'" + dir.string() + "': no dataset.json (not a dataset directory)");
  }
  const json identity = ReadIdentity(identity_file);
  const std::uint64_t count = identity.at("count").get<std::uint64_t>();
  std::map<std::uint64_t, json> items;
  std::map<std::uint64_t, fs::path> owner;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir / "manifest", error)) {
    if (entry.path().extension() != ".jsonl") continue;
    for (auto& [index, line] : ReadManifest(entry.path(), /*repair=*/false)) {
      const auto [known, inserted] = owner.emplace(index, entry.path());
      if (!inserted && items[index] != line) {
        throw InputError("item " + std::to_string(index) + " differs between " +
                         known->second.string() + " and " + entry.path().string());
      }
      items[index] = line;
    }
  }
  std::string missing;
  int missing_count = 0;
  for (std::uint64_t i = 0; i < count; ++i) {
    if (items.count(i)) continue;
    if (++missing_count <= 10) missing += " " + std::to_string(i);
  }
  if (missing_count > 0) {
    throw InputError("'" + dir.string() + "': " + std::to_string(missing_count) + " of " +
                     std::to_string(count) + " items not made yet:" + missing +
                     (missing_count > 10 ? " ..." : "") + " (run the missing shards)");
  }
  // Streamed to their files: the annotations of a large dataset need not fit in memory.
  AtomicFile manifest(dir / "manifest.jsonl"), annotations(dir / "annotations.jsonl");
  internal::DatasetChecksumStream sum;
  for (std::uint64_t i = 0; i < count; ++i) {
    const json& line = items[i];
    for (const auto& [key, file] : line.items()) {
      if (!file.is_object()) continue;
      const std::string checksum = file.at(internal::kDatasetChecksumKey).get<std::string>();
      sum.Text(checksum);
      if (verify_files &&
          Checksum(internal::ReadWholeFile(dir / file.at("path").get<std::string>())) != checksum) {
        throw InputError((dir / file.at("path").get<std::string>()).string() +
                         ": checksum does not match the manifest (damaged or changed)");
      }
    }
    manifest.Append(line.dump() + "\n");
    annotations.Append(
        internal::ReadWholeFile(dir / line.at("annotation").at("path").get<std::string>()));
  }
  // manifest.jsonl marks a finalized dataset (train-forest and eval-forest read it):
  // it is renamed last, once both files are whole.
  manifest.Close();
  annotations.Close();
  annotations.Rename();
  manifest.Rename();
  RemoveStrayTemporaries(dir);
  return {count, sum.Hex()};
}

}  // namespace handloop::sim
