// The metrics of a finished drop (docs/MODEL.md §8) from what its integration kept: the recorder's history and
// running peaks, the contact-force peaks of every internal step and the dissipated work. Shared by the
// single-plane simulation (core/simulation.cc) and the rigid rotor's (core/rigid_rotor_simulation.cc), which
// summarizes each bearing plane as a drop of its own.
#ifndef TDB_CORE_DROP_SUMMARY_H_
#define TDB_CORE_DROP_SUMMARY_H_

#include "core/drop_recorder.h"
#include "core/parameters.h"
#include "core/simulation.h"
#include "core/touchdown_model.h"

namespace tdb {

// Largest contact forces, checked at every internal step (the output grid could miss a short impact peak).
struct PeakTracker {
  double radial = 0, radial_time = kNotApplicable;
  double axial = 0, axial_time = kNotApplicable;
  void Update(const TouchdownModel& model, double t, const double* y, const ContactModes& modes) {
    double fr = 0, fa = 0;
    model.ContactForces(y, modes, &fr, &fa);
    if (fr > radial) radial = fr, radial_time = t;
    if (fa > axial) axial = fa, axial_time = t;
  }
};

// Ends `recorder` into result->series (end_time, the impact window's end) and fills result->metrics: the peaks,
// contact stresses, dissipated work (`work`: kDissipationSize entries [J]), capacity and excursion, the settle
// window's whirl, the thermal metrics, the end rotor speed and metrics_wall_time_s. `parameters` resolved.
void CompleteDropMetrics(const ModelParameters& parameters, const TouchdownModel& model,
                         const SimulationOptions& options, const PeakTracker& peaks, const double* work,
                         DropRecorder& recorder, SimulationResult* result);

}  // namespace tdb

#endif  // TDB_CORE_DROP_SUMMARY_H_
