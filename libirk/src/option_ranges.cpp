#include "irk/option_ranges.hpp"

#include <cmath>

#include "irk/errors.hpp"

namespace irk {

std::string OptionRange::key() const {
  const std::string path = file_key;
  return path.substr(path.rfind('.') + 1);
}

std::string OptionRange::problem(double value) const {
  if (!std::isfinite(value)) return "expected a finite number, got " + formatNumber(value);
  if (!(value >= lo && value <= hi)) {
    return "expected a value in [" + formatNumber(lo) + ", " + formatNumber(hi) + "], got " + formatNumber(value);
  }
  return {};
}

void OptionRange::check(double value) const {
  if (!(value >= lo && value <= hi)) throw InputError(std::string(name) + ": " + problem(value));
}

const std::vector<const OptionRange*>& optionRanges() {
  using namespace ranges;
  static const std::vector<const OptionRange*> all = {
      &kDt,
      &kJointCenteringGain,
      &kSafetyDistance,
      &kSigma1,
      &kSigma2,
      &kDamperSpeed,
      &kRecoveryGain,
      &kOtmmSigmaS,
      &kKappa,
      &kCharacteristicLength,
      &kPositionFactorLower,
      &kPositionFactorUpper,
      &kVelocityFactor,
      &kAccelerationFactor,
      &kPositionGain,
      &kOrientationGain,
      &kDamping,
      &kMaxDamping,
      &kBaselineSigmaS,
      &kPinvTolerance,
      &kGpmGain,
      &kInfluenceDistance,
      &kTaskWeight,
      &kVelocityWeight,
      &kObstacleWeight,
      &kCircleRadius,
      &kCirclePeriod,
      &kCloudResolution,
      &kCameraWidth,
      &kCameraHeight,
      &kCameraFov,
      &kCameraRate,
      &kCameraMinRange,
      &kCameraMaxRange,
      &kCameraNoise,
      &kSelfFilterPadding,
      &kPlantTimestep,
      &kPlantVelocityGain,
      &kPlantKp,
      &kPlantKv,
      &kPlantEncoderNoise,
      &kPlantClearanceReach,
  };
  return all;
}

}  // namespace irk
