#pragma once
// How long idle OpenMP threads spin before they sleep, for the three processes of a coupled run.
// Each process blocks on its channel while the others work; libgomp's default (300,000 spins
// after every parallel region) keeps the blocked process's threads busy on the cores the working
// one needs. bench/coupled (sample D, 8168 grains, 100 DEM substeps, 2 cores): with the default
// the coupling overhead was 11.3% of 24.45 s; with 10,000 spins 6.4% of 22.19 s; with 1,000 the
// DEM slowed to 28.45 s. At the workflows' 5 substeps a coupling step is short and the spin
// after each process's last region overlaps the next process's work (session 19, `mush run`,
// shear stage only, 2 cores, seconds for N coupling steps, two runs each):
//   spins            demo (2477 grains, 2000)  C (5055, 1500)  D (8168, 1200)
//   10,000           12.9 / 13.3               13.4 / 14.9     17.1 / 15.9
//   3,000            9.4 / 9.6                 12.2 / 12.1     15.0 / 14.9
//   1,000            9.5 / 9.6                 12.0 / 12.2     15.3 / 15.4
//   100 / passive    9.8 / 11.0                12.5 (passive)  15.6 / 15.7 (passive)
// (OMP_WAIT_POLICY=active, which never sleeps: 118 s for the demo's 2000 steps.)
namespace mush::coupler {

inline constexpr const char* default_gomp_spincount = "3000";

// When neither GOMP_SPINCOUNT nor OMP_WAIT_POLICY is set, sets GOMP_SPINCOUNT for this process
// and its children and restarts this executable once (libgomp reads it when it loads). A user's
// own setting is left alone. Returns only when nothing had to be done, or if the restart fails.
void apply_default_omp_wait(char** argv);

} // namespace mush::coupler
