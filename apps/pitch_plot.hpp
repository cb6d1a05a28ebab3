#pragma once
// The pitch command's figure (PNG through gnuplot): alpha with the envelope of its extrema and the
// slowly-varying envelope, both drawn about the local trim; the dynamic pressure; the control
// torque and the pitch rate. Angles in the figure in degrees.
#include <string>
#include <vector>

#include "capsule/dynamics/pitch.hpp"
#include "capsule/dynamics/pitch_analysis.hpp"

namespace capsule::cli {

void plot_pitch_run(const std::string& path, const dynamics::PitchRun& run,
                    const std::vector<dynamics::AmplitudePoint>& envelope,
                    const std::vector<dynamics::AmplitudePoint>& slowly_varying, const std::string& title);

}  // namespace capsule::cli
