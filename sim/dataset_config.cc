// The dataset config file (sim/DATASET.md): every key optional, each checked with its
// file, line and key, as scenario files are.
#include <algorithm>

#include "sim/dataset.h"
#include "sim/input_error.h"
#include "sim/internal/json_lines.h"
#include "sim/internal/scenario_fields.h"

namespace handloop::sim {

namespace {

// [low, high] with min <= low <= high <= max.
std::pair<double, double> Range(const internal::YamlField& field, double min, double max) {
  const std::vector<internal::YamlField> items = field.Items();
  if (items.size() != 2) field.Fail("expected [low, high]");
  const double low = items[0].Number(min, max), high = items[1].Number(min, max);
  if (low > high) field.Fail("low above high");
  return {low, high};
}

}  // namespace

DatasetConfig ParseDatasetConfig(const std::string& text, const std::string& file) {
  using internal::YamlField;
  DatasetConfig config = DefaultDatasetConfig();
  config.text = text;
  const YamlField root = YamlField::Parse(text, file);
  if (!root.IsMap()) root.Fail("a dataset config is a map of keys (sim/DATASET.md)");
  root.ExpectMap({"seed", "intrinsics", "sensor", "distance_mm", "egocentric_fraction",
                  "palm_away_fraction", "shapes", "sides", "background"});
  if (auto v = root.Get("seed")) config.seed = v->Uint64();
  if (auto v = root.Get("intrinsics")) {
    std::string name;
    internal::ParseIntrinsics(*v, &config.intrinsics, &name);
  }
  if (auto v = root.Get("sensor")) {
    config.sensor = internal::ParseSensorProfile(*v, std::filesystem::path(file).parent_path());
  }
  if (auto v = root.Get("distance_mm")) {
    std::tie(config.distance_min_mm, config.distance_max_mm) = Range(*v, 100.0, 5000.0);
  }
  if (auto v = root.Get("egocentric_fraction")) config.egocentric_fraction = v->Number(0.0, 1.0);
  if (auto v = root.Get("palm_away_fraction")) config.palm_away_fraction = v->Number(0.0, 1.0);
  if (auto v = root.Get("shapes")) {
    config.shapes.clear();
    for (const YamlField& item : v->Items()) {
      DatasetShape shape;
      if (item.IsMap()) internal::ParseHandShape(item, &shape.shape, &shape.keys);
      if (!item.IsMap() && item.Text() != "default") item.Fail("a shape map or `default`");
      if (shape.keys.empty()) shape.keys.push_back("default");
      config.shapes.push_back(std::move(shape));
    }
    if (config.shapes.empty()) v->Fail("at least one shape");
  }
  if (auto v = root.Get("sides")) {
    config.sides.clear();
    for (const YamlField& item : v->Items()) {
      config.sides.push_back(item.Choice({"right", "left"}) == "left" ? Side::kLeft : Side::kRight);
    }
    if (config.sides.empty()) v->Fail("at least one side");
  }
  if (auto v = root.Get("background")) {
    v->ExpectMap({"wall_probability", "wall_gap_mm", "sphere_probability"});
    if (auto w = v->Get("wall_probability")) config.wall_probability = w->Number(0.0, 1.0);
    if (auto w = v->Get("wall_gap_mm")) {
      std::tie(config.wall_gap_min_mm, config.wall_gap_max_mm) = Range(*w, 10.0, 5000.0);
    }
    if (auto w = v->Get("sphere_probability")) config.sphere_probability = w->Number(0.0, 1.0);
  }
  config.sensor.parameters.frame_drop_probability = 0.0;
  return config;
}

DatasetConfig LoadDatasetConfig(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) {
    throw InputError("--config '" + file.string() + "': no such file");
  }
  return ParseDatasetConfig(internal::ReadWholeFile(file), file.string());
}

}  // namespace handloop::sim
