// The `faults` section of scenario files (sim/faults.h, scenarios/README.md).
#include "sim/internal/scenario_fields.h"

namespace handloop::sim::internal {
namespace {

// Keys each kind takes besides kind and its frames.
std::vector<std::string> KindKeys(FaultKind kind) {
  switch (kind) {
    case FaultKind::kDrop:
      return {"probability"};
    case FaultKind::kInvalidPixels:
      return {"fraction", "block_px"};
    case FaultKind::kZeroFrame:
      return {};
    case FaultKind::kWrongSize:
      return {"width", "height"};
    case FaultKind::kTeleport:
      return {"offset_mm"};
  }
  return {};
}

Fault ParseFault(const YamlField& field, int frame_count) {
  field.ExpectMap({"kind", "frame", "frames", "probability", "fraction", "block_px", "width",
                   "height", "offset_mm"});
  Fault fault;
  const std::string kind = field.Required("kind").Choice(
      {"drop", "invalid_pixels", "zero_frame", "wrong_size", "teleport"});
  fault.kind = kind == "drop"             ? FaultKind::kDrop
               : kind == "invalid_pixels" ? FaultKind::kInvalidPixels
               : kind == "zero_frame"     ? FaultKind::kZeroFrame
               : kind == "wrong_size"     ? FaultKind::kWrongSize
                                          : FaultKind::kTeleport;
  const std::vector<std::string> allowed = KindKeys(fault.kind);
  for (const auto& [key, value] : field.Entries()) {
    const bool common = key == "kind" || key == "frame" || key == "frames";
    if (!common && std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      value.Fail("does not apply to a " + kind + " fault");
    }
  }

  // Frames: `frame: N` or `frames: [first, last]`, inside the scenario.
  const auto frame = field.Get("frame");
  const auto frames = field.Get("frames");
  if ((frame ? 1 : 0) + (frames ? 1 : 0) != 1) field.Fail("needs exactly one of frame, frames");
  const int last_frame = frame_count - 1;
  if (frame) {
    fault.first_frame = fault.last_frame = frame->Integer(0, last_frame);
  } else {
    if (fault.kind == FaultKind::kTeleport) frames->Fail("a teleport takes one frame (frame: N)");
    const std::vector<YamlField> items = frames->Items();
    if (items.size() != 2) frames->Fail("must be [first, last]");
    fault.first_frame = items[0].Integer(0, last_frame);
    fault.last_frame = items[1].Integer(0, last_frame);
    if (fault.last_frame < fault.first_frame) frames->Fail("last frame before the first");
  }

  if (auto v = field.Get("probability")) fault.probability = v->Number(0.0, 1.0);
  if (auto v = field.Get("fraction")) fault.fraction = v->Number(0.0, 1.0);
  if (auto v = field.Get("block_px")) fault.block_px = v->Integer(1, 4096);
  if (auto v = field.Get("width")) fault.width = v->Integer(1, 4096);
  if (auto v = field.Get("height")) fault.height = v->Integer(1, 4096);
  if (fault.kind == FaultKind::kTeleport) {
    fault.offset_mm = field.Required("offset_mm").Vector3(kMaxLengthMm);
  }
  return fault;
}

}  // namespace

void ParseFaults(const YamlField& field, int frame_count, std::vector<Fault>* faults) {
  for (const YamlField& item : ListOrOne(field)) {
    Fault fault = ParseFault(item, frame_count);
    fault.index = static_cast<int>(faults->size());
    faults->push_back(fault);
  }
  if (faults->size() > 1000) field.Fail("at most 1000 faults");
}

}  // namespace handloop::sim::internal
