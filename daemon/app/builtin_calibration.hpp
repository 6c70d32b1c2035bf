#pragma once
// The nominal calibrations shipped in config/calibration/, compiled in: what saloamd uses when
// sensor.calibration is "" (with a warning: a real unit needs its own calibration).

#include <string>

#include "drivers/velodyne/calibration.hpp"
#include "drivers/velodyne/model.hpp"

namespace saloam::app {

/// The calibration of sensor.calibration, or the nominal one of `model` if `path` is empty.
/// Throws velodyne::CalibrationError naming the file, laser and field (or the model without one).
velodyne::Calibration load_sensor_calibration(velodyne::Model model, const std::string& path);

}  // namespace saloam::app
