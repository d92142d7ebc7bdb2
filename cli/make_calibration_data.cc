// tdb_make_calibration_data STUDY OUT_DIR: writes the synthetic drop recordings of studies/data/ from the model
// of STUDY (the paper's rotor: studies/paper_3000rpm.yaml) at documented "true" values, with the calibration
// library's generator (calibration/synthetic_data.h: seeded, platform-independent noise). Each CSV's header
// comment says SYNTHETIC, the truth, the sigmas, the biases, the seed and this command.
//
//   build/bin/tdb_make_calibration_data studies/paper_3000rpm.yaml studies/data   (from the project root)
#include <cstdint>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "calibration/synthetic_data.h"
#include "cli/atomic_file.h"
#include "cli/study_loader.h"
#include "study/model_keys.h"

namespace {

// the truth and the rig: what the example calibration (studies/paper_calibration.yaml) should recover
constexpr double kTrueKappa = 0.1;              // [s/m]
constexpr double kTrueSupportStiffness = 1e9;   // [N/m] tdb.support.axial_stiffness
constexpr double kTrueSupportDamping = 3e5;     // [N*s/m] tdb.support.axial_damping
constexpr double kDuration = 0.06;              // [s]
constexpr double kSampleRate = 10e3;            // [Hz]
constexpr double kSigmaZ = 1e-6, kBiasZ = 2e-6;            // [m]
constexpr double kSigmaForce = 200.0, kBiasForce = 150.0;  // [N]

struct DropCase {
  double axial_clearance;  // [m]
  std::uint32_t seed;
  const char* file;
};
const DropCase kDrops[] = {{0.2e-3, 11, "drop_ca0.2mm.csv"}, {0.3e-3, 12, "drop_ca0.3mm.csv"},
                           {0.4e-3, 13, "drop_ca0.4mm.csv"}};

}  // namespace

int main(int argc, char** argv) {
  using namespace tdb;
  if (argc != 3) {
    std::cerr << "usage: tdb_make_calibration_data STUDY OUT_DIR   (e.g. studies/paper_3000rpm.yaml studies/data)\n";
    return 2;
  }
  try {
    const cli::Study study = cli::LoadStudyFile(argv[1]);
    const std::filesystem::path out = argv[2];
    cli::CreateFolder(out);
    for (const DropCase& drop : kDrops) {
      ModelParameters truth = study.parameters.model;  // derived defaults resolved by the simulator
      truth.contact.kappa = kTrueKappa;  // both contacts (contact.radial/axial.kappa derive from it)
      truth.tdb.support.axial_stiffness = kTrueSupportStiffness;
      truth.tdb.support.axial_damping = kTrueSupportDamping;
      truth.tdb.axial_clearance = drop.axial_clearance;
      SimulationOptions options = study.parameters.options;
      options.duration = kDuration;
      options.output_interval = 1e-4;
      options.relative_tolerance = 1e-6;
      calibration::SyntheticDropOptions synthetic;
      synthetic.sample_rate = kSampleRate;
      synthetic.channels = {{"z", kSigmaZ, kBiasZ}, {"axial_force", kSigmaForce, kBiasForce}};
      synthetic.seed = drop.seed;
      const calibration::SyntheticDropResult result = calibration::GenerateSyntheticDrop(truth, options, synthetic);
      if (!result.ok) {
        std::cerr << "tdb_make_calibration_data: " << drop.file << ": " << result.message << "\n";
        return 3;
      }
      std::string text = fmt::format(
          "# SYNTHETIC drop recording, not measured: made with tdb's simulator and calibration/synthetic_data.h.\n"
          "# Rotor and bearing: {} (the paper's rotor), drop at {} rad/s, tdb.axial_clearance = {} m.\n"
          "# Truth: contact.kappa = {} s/m, tdb.support.axial_stiffness = {} N/m, tdb.support.axial_damping = {} "
          "N*s/m.\n"
          "# Simulated {} s at relative_tolerance 1e-6, sampled at {} Hz.\n"
          "# Sensor noise (Gaussian) sigma: z {} m, axial_force {} N; bias added: z {} m, axial_force {} N; seed {}.\n"
          "# Reproduce (from the project root): build/bin/tdb_make_calibration_data {} {}\n"
          "# Columns: time [ms], z_um [um] (axial rotor position), Fa_kN [kN] (axial force on the bearing).\n"
          "time,z_um,Fa_kN\n",
          argv[1], cli::FormatNumber(truth.rotor.drop_speed), cli::FormatNumber(drop.axial_clearance),
          cli::FormatNumber(kTrueKappa), cli::FormatNumber(kTrueSupportStiffness),
          cli::FormatNumber(kTrueSupportDamping), cli::FormatNumber(kDuration), cli::FormatNumber(kSampleRate),
          cli::FormatNumber(kSigmaZ), cli::FormatNumber(kSigmaForce), cli::FormatNumber(kBiasZ),
          cli::FormatNumber(kBiasForce), drop.seed, argv[1], argv[2]);
      const calibration::MeasuredChannel* z = result.drop.Find("z");
      const calibration::MeasuredChannel* force = result.drop.Find("axial_force");
      for (std::size_t i = 0; i < z->times.size(); ++i)
        text += fmt::format("{:.4f},{:.4f},{:.5f}\n", z->times[i] * 1e3, z->values[i] * 1e6, force->values[i] * 1e-3);
      cli::WriteFileAtomically(out / drop.file, text);
      std::cerr << "wrote " << (out / drop.file).string() << " (" << z->times.size() << " samples)\n";
    }
    return 0;
  } catch (const std::exception& error) {
    std::cerr << "tdb_make_calibration_data: " << error.what() << "\n";
    return 2;
  }
}
