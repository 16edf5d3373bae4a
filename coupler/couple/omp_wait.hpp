#pragma once
// How long idle OpenMP threads spin before they sleep, for the three processes of a coupled run.
// Each process blocks on its channel while the others work; libgomp's default (300,000 spins
// after every parallel region) keeps the blocked process's threads busy on the cores the working
// one needs. bench/coupled (sample D, 8168 grains, 2 cores): with the default the coupling
// overhead was 11.3% of 24.45 s; with 10,000 spins 6.4% of 22.19 s (the exchange and the mapping
// no longer compete with spinning threads, and the DEM's own steps still spin between regions);
// with 1,000 the DEM slowed to 28.45 s.
namespace mush::coupler {

inline constexpr const char* default_gomp_spincount = "10000";

// When neither GOMP_SPINCOUNT nor OMP_WAIT_POLICY is set, sets GOMP_SPINCOUNT for this process
// and its children and restarts this executable once (libgomp reads it when it loads). A user's
// own setting is left alone. Returns only when nothing had to be done, or if the restart fails.
void apply_default_omp_wait(char** argv);

} // namespace mush::coupler
