#include "learning/dataset.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "common/fnv1a.h"

namespace warmstart::learning {
namespace {

namespace fs = std::filesystem;

constexpr char kSchema[] = "warmstart.dataset/1";
constexpr char kMagic[4] = {'W', 'S', 'D', 'S'};
constexpr uint32_t kShardVersion = 1;
constexpr size_t kHeaderBytes = 32;

void PutU32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

void PutF32(std::string* out, float f) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  PutU32(out, v);
}

uint32_t GetU32(const std::string& in, size_t* at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) {
    v |= static_cast<uint32_t>(static_cast<unsigned char>(in[*at + i])) << (8 * i);
  }
  *at += 4;
  return v;
}

float GetF32(const std::string& in, size_t* at) {
  const uint32_t v = GetU32(in, at);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

size_t RecordBytes(const DatasetMeta& meta) {
  return 4 * (2 + static_cast<size_t>(meta.depth_values()) + kInertialSize +
              meta.waypoint_values() + meta.piece_count);
}

bool AllFinite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

std::string ReadBinaryFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string ShardName(size_t index) {
  std::ostringstream name;
  name << "shard-" << std::setw(5) << std::setfill('0') << index << ".bin";
  return name.str();
}

}  // namespace

DatasetSample MakeSample(const Observation& obs, const InitialGuess& expert_solution,
                         const DepthInputConfig& depth_config, uint32_t flight_index,
                         uint32_t replan_index) {
  DatasetSample s;
  s.flight_index = flight_index;
  s.replan_index = replan_index;
  s.depth_m = DownsampleDepth(obs.depth, depth_config);
  const InertialVector24 x = InertialVector(obs);
  for (int i = 0; i < kInertialSize; ++i) s.inertial[i] = static_cast<float>(x(i));
  const Eigen::MatrixXd body = WaypointsToBody(obs, expert_solution.waypoints);
  s.waypoints_body_m.assign(body.data(), body.data() + body.size());  // column-major
  s.durations_s.assign(expert_solution.durations_s.data(),
                       expert_solution.durations_s.data() + expert_solution.durations_s.size());
  return s;
}

DatasetSample MirrorSample(const DatasetSample& sample, int width_px, int height_px,
                           int dimension) {
  DatasetSample out = sample;
  for (int v = 0; v < height_px; ++v) {
    const float* row = sample.depth_m.data() + static_cast<size_t>(v) * width_px;
    float* dst = out.depth_m.data() + static_cast<size_t>(v) * width_px;
    for (int u = 0; u < width_px; ++u) dst[u] = row[width_px - 1 - u];
  }
  const double d[3] = {1, -1, 1};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.inertial[3 + 3 * r + c] = sample.inertial[3 + 3 * r + c] * d[r] * d[c];
  }
  for (int offset : {0, 12, 15, 18, 21}) out.inertial[offset + 1] = -sample.inertial[offset + 1];
  for (size_t i = 1; i < out.waypoints_body_m.size(); i += dimension) {
    out.waypoints_body_m[i] = -sample.waypoints_body_m[i];
  }
  return out;
}

const char* ToString(DropReason reason) {
  static const EnumNames<DropReason> names = {
      {DropReason::kExpertFailed, "expert_failed"},
      {DropReason::kCollision, "collision"},
      {DropReason::kFlightCrashed, "flight_crashed"},
      {DropReason::kNonFinite, "non_finite"},
      {DropReason::kBadShape, "bad_shape"}};
  return names.Name(reason);
}

std::vector<DropReason> AllDropReasons() {
  return {DropReason::kExpertFailed, DropReason::kCollision, DropReason::kFlightCrashed,
          DropReason::kNonFinite, DropReason::kBadShape};
}

std::string Fnv1a64Hex(const std::string& bytes) { return Hex16(Fnv1a64(bytes)); }

// ---- writer ------------------------------------------------------------------------------

DatasetWriter::DatasetWriter(std::string dir, DatasetMeta meta)
    : dir_(std::move(dir)), meta_(std::move(meta)) {
  if (meta_.piece_count < 1 || (meta_.dimension != 2 && meta_.dimension != 3) ||
      meta_.samples_per_shard < 1) {
    throw InputError(dir_ +
                     ": dataset meta: expected piece_count >= 1, dimension 2 or 3 and "
                     "samples_per_shard >= 1");
  }
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw InputError(dir_ + ": cannot create the dataset directory: " + ec.message());
  if (fs::exists(fs::path(dir_) / "index.json")) {
    throw InputError((fs::path(dir_) / "index.json").string() +
                     ": a dataset already exists here; choose another directory");
  }
  for (DropReason reason : AllDropReasons()) dropped_[ToString(reason)] = 0;
}

DatasetWriter::~DatasetWriter() {
  try {
    Finish();
  } catch (...) {
  }
}

bool DatasetWriter::Add(const DatasetSample& s) {
  if (finished_) throw std::logic_error("DatasetWriter::Add after Finish");
  if (s.depth_m.size() != static_cast<size_t>(meta_.depth_values()) ||
      s.waypoints_body_m.size() != static_cast<size_t>(meta_.waypoint_values()) ||
      s.durations_s.size() != static_cast<size_t>(meta_.piece_count)) {
    Drop(DropReason::kBadShape);
    return false;
  }
  const bool inertial_finite =
      std::all_of(s.inertial.begin(), s.inertial.end(), [](float x) { return std::isfinite(x); });
  if (!inertial_finite || !AllFinite(s.depth_m) || !AllFinite(s.waypoints_body_m) ||
      !AllFinite(s.durations_s)) {
    Drop(DropReason::kNonFinite);
    return false;
  }
  pending_.push_back(s);
  ++sample_count_;
  if (static_cast<int>(pending_.size()) >= meta_.samples_per_shard) FlushShard();
  return true;
}

void DatasetWriter::Drop(DropReason reason, int64_t count) { dropped_[ToString(reason)] += count; }

void DatasetWriter::FlushShard() {
  if (pending_.empty()) return;
  std::string bytes;
  bytes.reserve(kHeaderBytes + pending_.size() * RecordBytes(meta_));
  bytes.append(kMagic, 4);
  PutU32(&bytes, kShardVersion);
  PutU32(&bytes, static_cast<uint32_t>(pending_.size()));
  PutU32(&bytes, meta_.depth.width_px);
  PutU32(&bytes, meta_.depth.height_px);
  PutU32(&bytes, kInertialSize);
  PutU32(&bytes, meta_.waypoint_values());
  PutU32(&bytes, meta_.piece_count);
  for (const auto& s : pending_) {
    PutU32(&bytes, s.flight_index);
    PutU32(&bytes, s.replan_index);
    for (float f : s.depth_m) PutF32(&bytes, f);
    for (float f : s.inertial) PutF32(&bytes, f);
    for (float f : s.waypoints_body_m) PutF32(&bytes, f);
    for (float f : s.durations_s) PutF32(&bytes, f);
  }
  ShardInfo info;
  info.file = ShardName(shards_.size());
  info.samples = static_cast<int64_t>(pending_.size());
  info.fnv1a64 = Fnv1a64Hex(bytes);
  const std::string path = (fs::path(dir_) / info.file).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw InputError(path + ": cannot write the shard");
  shards_.push_back(info);
  pending_.clear();
}

void DatasetWriter::Finish() {
  if (finished_) return;
  finished_ = true;
  FlushShard();
  nlohmann::json index;
  index["schema"] = kSchema;
  index["sample_count"] = sample_count_;
  index["depth"] = meta_.depth.ToJson();
  index["inertial_size"] = kInertialSize;
  index["piece_count"] = meta_.piece_count;
  index["dimension"] = meta_.dimension;
  index["waypoint_values"] = meta_.waypoint_values();
  index["min_piece_duration_s"] = meta_.min_piece_duration_s;
  index["max_piece_duration_s"] = meta_.max_piece_duration_s;
  index["scene"] = meta_.scene;
  index["seeds"] = meta_.seeds;
  index["expert_config"] = meta_.expert_config;
  index["notes"] = meta_.notes;
  index["samples_per_shard"] = meta_.samples_per_shard;
  index["dropped"] = dropped_;
  nlohmann::json shards = nlohmann::json::array();
  for (const auto& s : shards_) {
    shards.push_back({{"file", s.file}, {"samples", s.samples}, {"fnv1a64", s.fnv1a64}});
  }
  index["shards"] = shards;
  WriteJsonFile((fs::path(dir_) / "index.json").string(), index);
}

// ---- reader ------------------------------------------------------------------------------

namespace {

// The index's description of the samples (everything but the counts and shards).
void ReadIndexMeta(JsonObjectReader& r, const nlohmann::json& index, DatasetMeta* meta) {
  {
    JsonObjectReader depth = r.Object("depth");
    meta->depth.Read(&depth);
    depth.ExpectNoUnknownKeys();
  }
  if (r.Integer("inertial_size") != kInertialSize) {
    r.Fail("inertial_size", std::to_string(kInertialSize), index.at("inertial_size"));
  }
  meta->piece_count = r.Integer("piece_count");
  if (meta->piece_count < 1 || meta->piece_count > kMaxPieceCount) {
    r.Fail("piece_count", "an integer in [1, " + std::to_string(kMaxPieceCount) + "]",
           index.at("piece_count"));
  }
  meta->dimension = r.Integer("dimension");
  if (meta->dimension != 2 && meta->dimension != 3) {
    r.Fail("dimension", "2 or 3", index.at("dimension"));
  }
  if (r.Integer("waypoint_values") != meta->waypoint_values()) {
    r.Fail("waypoint_values", "dimension * (piece_count - 1)", index.at("waypoint_values"));
  }
  meta->min_piece_duration_s = r.PositiveNumber("min_piece_duration_s");
  meta->max_piece_duration_s = r.PositiveNumber("max_piece_duration_s");
  meta->scene = r.String("scene");
  const auto& seeds = r.Raw("seeds");
  if (!seeds.is_array()) r.Fail("seeds", "an array of unsigned integers", seeds);
  for (const auto& s : seeds) {
    if (!s.is_number_unsigned() && !(s.is_number_integer() && s.get<int64_t>() >= 0)) {
      r.Fail("seeds", "an array of unsigned integers", seeds);
    }
    meta->seeds.push_back(s.get<uint64_t>());
  }
  meta->expert_config = r.Raw("expert_config");
  if (!meta->expert_config.is_object()) {
    r.Fail("expert_config", "an object", meta->expert_config);
  }
  meta->notes = r.Raw("notes");
  if (!meta->notes.is_object()) r.Fail("notes", "an object", meta->notes);
  meta->samples_per_shard = r.Integer("samples_per_shard");
}

// The `dropped` object: a count >= 0 per drop reason.
void ReadDropCounts(JsonObjectReader& r, std::map<std::string, int64_t>* counts) {
  JsonObjectReader dropped = r.Object("dropped");
  for (DropReason reason : AllDropReasons()) {
    const int n = dropped.Integer(ToString(reason), 0);
    if (n < 0) dropped.Fail(ToString(reason), "a count >= 0", n);
    (*counts)[ToString(reason)] = n;
  }
  dropped.ExpectNoUnknownKeys();
}

// The `shards` array; returns the samples they hold together.
int64_t ReadShardList(JsonObjectReader& r, std::vector<ShardInfo>* shards) {
  int64_t total = 0;
  for (auto& shard : r.ObjectArray("shards")) {
    ShardInfo info;
    info.file = shard.String("file");
    if (info.file.find('/') != std::string::npos || info.file.find("..") != std::string::npos) {
      shard.Fail("file", "a file name inside the dataset directory", info.file);
    }
    info.samples = shard.Integer("samples");
    if (info.samples < 1) shard.Fail("samples", "a count >= 1", info.samples);
    info.fnv1a64 = shard.String("fnv1a64");
    shard.ExpectNoUnknownKeys();
    total += info.samples;
    shards->push_back(info);
  }
  return total;
}

}  // namespace

DatasetReader::DatasetReader(std::string dir) : dir_(std::move(dir)) {
  const std::string index_path = (fs::path(dir_) / "index.json").string();
  if (!fs::exists(index_path)) {
    throw InputError(index_path +
                     ": no dataset index here (expected a directory written by "
                     "DatasetWriter)");
  }
  index_hash_ = Fnv1a64Hex(ReadBinaryFile(index_path));
  const nlohmann::json index = ReadJsonFile(index_path);
  JsonObjectReader r(index, index_path);
  r.ExpectSchema(kSchema);
  sample_count_ = r.Integer("sample_count");
  ReadIndexMeta(r, index, &meta_);
  ReadDropCounts(r, &dropped_);
  const int64_t total = ReadShardList(r, &shards_);
  r.ExpectNoUnknownKeys();
  if (total != sample_count_) {
    throw InputError(index_path + ": sample_count: expected the sum of the shards' samples (" +
                     std::to_string(total) + "), got " + std::to_string(sample_count_));
  }
  for (const auto& shard : shards_) {
    const fs::path path = fs::path(dir_) / shard.file;
    if (!fs::exists(path))
      throw InputError(path.string() + ": shard listed in index.json is missing");
  }
}

std::vector<DatasetSample> DatasetReader::ReadShard(size_t index) const {
  const ShardInfo& info = shards_.at(index);
  const std::string path = (fs::path(dir_) / info.file).string();
  const std::string bytes = ReadBinaryFile(path);
  const size_t expected_size =
      kHeaderBytes + static_cast<size_t>(info.samples) * RecordBytes(meta_);
  if (bytes.size() != expected_size) {
    throw InputError(path + ": expected " + std::to_string(expected_size) + " bytes for " +
                     std::to_string(info.samples) + " samples, got " +
                     std::to_string(bytes.size()) + " (truncated or not a warmstart shard)");
  }
  if (std::memcmp(bytes.data(), kMagic, 4) != 0) {
    throw InputError(path + ": not a warmstart dataset shard (bad magic)");
  }
  const std::string hash = Fnv1a64Hex(bytes);
  if (hash != info.fnv1a64) {
    throw InputError(path + ": content hash " + hash + " does not match index.json (" +
                     info.fnv1a64 + "): the shard was modified or corrupted");
  }
  size_t at = 4;
  const uint32_t header[7] = {GetU32(bytes, &at), GetU32(bytes, &at), GetU32(bytes, &at),
                              GetU32(bytes, &at), GetU32(bytes, &at), GetU32(bytes, &at),
                              GetU32(bytes, &at)};
  const uint32_t expected[7] = {kShardVersion,
                                static_cast<uint32_t>(info.samples),
                                static_cast<uint32_t>(meta_.depth.width_px),
                                static_cast<uint32_t>(meta_.depth.height_px),
                                kInertialSize,
                                static_cast<uint32_t>(meta_.waypoint_values()),
                                static_cast<uint32_t>(meta_.piece_count)};
  const char* names[7] = {"version",       "sample count",    "depth width",    "depth height",
                          "inertial size", "waypoint values", "duration values"};
  for (int i = 0; i < 7; ++i) {
    if (header[i] != expected[i]) {
      throw InputError(path + ": header " + names[i] + ": expected " + std::to_string(expected[i]) +
                       " (from index.json), got " + std::to_string(header[i]));
    }
  }
  std::vector<DatasetSample> samples(static_cast<size_t>(info.samples));
  for (auto& s : samples) {
    s.flight_index = GetU32(bytes, &at);
    s.replan_index = GetU32(bytes, &at);
    s.depth_m.resize(meta_.depth_values());
    for (float& f : s.depth_m) f = GetF32(bytes, &at);
    for (float& f : s.inertial) f = GetF32(bytes, &at);
    s.waypoints_body_m.resize(meta_.waypoint_values());
    for (float& f : s.waypoints_body_m) f = GetF32(bytes, &at);
    s.durations_s.resize(meta_.piece_count);
    for (float& f : s.durations_s) f = GetF32(bytes, &at);
  }
  return samples;
}

std::vector<DatasetSample> DatasetReader::ReadAll() const {
  std::vector<DatasetSample> all;
  all.reserve(static_cast<size_t>(sample_count_));
  for (size_t i = 0; i < shards_.size(); ++i) {
    auto shard = ReadShard(i);
    std::move(shard.begin(), shard.end(), std::back_inserter(all));
  }
  return all;
}

}  // namespace warmstart::learning
