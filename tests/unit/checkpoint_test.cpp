// io/checkpoint: the State round-trips bit for bit, equal states give equal bytes, and a
// truncated, corrupted or foreign-version file is refused with a message naming it.
#include "io/checkpoint.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <bit>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "../common/test_util.h"

// HDF5 1.10 leaks a few internal buffers on some error paths of a corrupted file (the
// CorruptedFile test meets them); LeakSanitizer reads this hook (ASan builds only).
extern "C" const char* __lsan_default_suppressions() { return "leak:libhdf5_serial\n"; }

namespace moldfill::io {
namespace {

namespace fs = std::filesystem;
using namespace moldfill::test;

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// A state with every member set to something non-default (nx × ny elements, n particles).
sim::State sample_state(int nx, int ny, int n_particles) {
  std::mt19937_64 g(42);
  std::uniform_real_distribution<double> u(-1, 1);
  sim::State s;
  s.t = 0.4 + 1e-17;
  s.step = 160;
  s.phi.resize(4 * nx * ny);
  for (auto& v : s.phi) v = u(g);
  const int n_nodes = (2 * nx + 1) * (2 * ny + 1);
  s.wetted.resize(n_nodes);
  for (int k = 0; k < n_nodes; ++k) s.wetted[k] = k % 3 == 0;
  s.flow.velocity.resize(2 * n_nodes);
  for (auto& v : s.flow.velocity) v = u(g);
  s.flow.pressure.resize(3 * nx * ny);
  for (auto& v : s.flow.pressure) v = u(g) * 1e300;
  auto& P = s.particles;
  for (int i = 0; i < n_particles; ++i) {
    const int k =
        P.add(100 + i, i / 50 + 1, 5 + u(g), 0.5 + 0.4 * u(g), 0.025, 16,
              i % 7 == 0 ? particles::Motion::prescribed : particles::Motion::free, {u(g), u(g)}, u(g));
    P.theta[k] = u(g);
    P.u[k] = u(g), P.v[k] = u(g), P.omega[k] = u(g);
    P.u_prev[k] = u(g), P.v_prev[k] = u(g), P.omega_prev[k] = u(g);
    P.has_history[k] = i % 2;
    P.fx[k] = u(g), P.fy[k] = u(g), P.torque[k] = u(g);
  }
  s.front = {9.5, 6.25, 6.125, -1e-3, 1.0 + 1e-3};
  s.fluid_lost = 1.25e-7;
  s.initial_volume = 1.0 - 1e-16;
  s.injection.next_id = 100 + n_particles;
  s.injection.n_sets = 9;
  s.injection.rng.seed(7);
  s.injection.rng.discard(12345);
  for (int i = 0; i < 50; ++i) s.injection.pattern.push_back({u(g), u(g)});
  auto& T = s.totals;
  T.picard_total = 1L << 40;
  T.picard_max = 17;
  T.factorizations = 3200;
  T.analyses = 3;
  T.max_concentration_substeps = 2;
  T.skipped_injections = 5;
  T.particles_removed = 1;
  T.dropped_points_max = 4;
  T.worst_overlap = 1e-4;
  T.worst_penetration = 2e-5;
  T.phi_min = -0.01;
  T.phi_max = 1.01;
  return s;
}

template <class T>
void expect_bits(const std::vector<T>& a, const std::vector<T>& b, const char* name) {
  ASSERT_EQ(a.size(), b.size()) << name;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if constexpr (std::is_same_v<T, double>)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a[k]), std::bit_cast<std::uint64_t>(b[k]))
          << name << "[" << k << "]";
    else
      ASSERT_EQ(a[k], b[k]) << name << "[" << k << "]";
  }
}
void expect_bits(double a, double b, const char* name) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b)) << name;
}

void expect_same_state(const sim::State& a, const sim::State& b) {
  expect_bits(a.t, b.t, "t");
  EXPECT_EQ(a.step, b.step);
  expect_bits(a.phi, b.phi, "phi");
  expect_bits(a.wetted, b.wetted, "wetted");
  expect_bits(a.flow.velocity, b.flow.velocity, "velocity");
  expect_bits(a.flow.pressure, b.flow.pressure, "pressure");
  const auto &P = a.particles, &Q = b.particles;
  expect_bits(P.id, Q.id, "id");
  expect_bits(P.set, Q.set, "set");
  expect_bits(P.x, Q.x, "x");
  expect_bits(P.y, Q.y, "y");
  expect_bits(P.radius, Q.radius, "radius");
  expect_bits(P.theta, Q.theta, "theta");
  expect_bits(P.u, Q.u, "u");
  expect_bits(P.v, Q.v, "v");
  expect_bits(P.omega, Q.omega, "omega");
  expect_bits(P.u_prev, Q.u_prev, "u_prev");
  expect_bits(P.v_prev, Q.v_prev, "v_prev");
  expect_bits(P.omega_prev, Q.omega_prev, "omega_prev");
  expect_bits(P.has_history, Q.has_history, "has_history");
  EXPECT_TRUE(P.motion == Q.motion);
  expect_bits(P.n_points, Q.n_points, "n_points");
  expect_bits(P.fx, Q.fx, "fx");
  expect_bits(P.fy, Q.fy, "fy");
  expect_bits(P.torque, Q.torque, "torque");
  expect_bits(a.front.fluid_volume, b.front.fluid_volume, "front.fluid_volume");
  expect_bits(a.front.front_x_center, b.front.front_x_center, "front.front_x_center");
  expect_bits(a.front.front_x_wall, b.front.front_x_wall, "front.front_x_wall");
  expect_bits(a.front.phi_min, b.front.phi_min, "front.phi_min");
  expect_bits(a.front.phi_max, b.front.phi_max, "front.phi_max");
  expect_bits(a.fluid_lost, b.fluid_lost, "fluid_lost");
  expect_bits(a.initial_volume, b.initial_volume, "initial_volume");
  expect_bits(a.theta, b.theta, "theta");
  expect_bits(a.initial_energy, b.initial_energy, "initial_energy");
  expect_bits(a.energy.advected, b.energy.advected, "energy.advected");
  expect_bits(a.energy.diffused, b.energy.diffused, "energy.diffused");
  expect_bits(a.energy.heating, b.energy.heating, "energy.heating");
  expect_bits(a.energy.capacity, b.energy.capacity, "energy.capacity");
  for (int k = 0; k < 4; ++k)
    expect_bits(a.energy.diffused_side[k], b.energy.diffused_side[k], "energy.diffused_side");
  EXPECT_EQ(a.injection.next_id, b.injection.next_id);
  EXPECT_EQ(a.injection.n_sets, b.injection.n_sets);
  EXPECT_TRUE(a.injection.rng == b.injection.rng);
  EXPECT_TRUE(a.injection.pattern == b.injection.pattern);
  const auto &T = a.totals, &U = b.totals;
  EXPECT_EQ(T.picard_total, U.picard_total);
  EXPECT_EQ(T.picard_max, U.picard_max);
  EXPECT_EQ(T.factorizations, U.factorizations);
  EXPECT_EQ(T.analyses, U.analyses);
  EXPECT_EQ(T.max_concentration_substeps, U.max_concentration_substeps);
  EXPECT_EQ(T.skipped_injections, U.skipped_injections);
  EXPECT_EQ(T.particles_removed, U.particles_removed);
  EXPECT_EQ(T.dropped_points_max, U.dropped_points_max);
  expect_bits(T.worst_overlap, U.worst_overlap, "worst_overlap");
  expect_bits(T.worst_penetration, U.worst_penetration, "worst_penetration");
  expect_bits(T.phi_min, U.phi_min, "totals.phi_min");
  expect_bits(T.phi_max, U.phi_max, "totals.phi_max");
}

const std::string case_yaml = "name: sample\nmesh: {nx: 20, ny: 4}\n# a comment\n";

TEST(CheckpointTest, StateLayoutIsTheOneTheFileCovers) {
  // A new State member must be added to io/checkpoint.cpp (writer and reader) and to this test;
  // then update the sizes here.
  EXPECT_EQ(sizeof(sim::RunTotals), 72u);
  EXPECT_EQ(sizeof(sim::FrontDiagnostics), 40u);
  EXPECT_EQ(sizeof(sim::InjectionState), 8u + sizeof(std::mt19937_64) + 24u);
  EXPECT_EQ(sizeof(particles::ParticleSet), 18 * 24u);
  EXPECT_EQ(sizeof(sim::State), 8u + 8u + 24u + 24u + 48u + sizeof(particles::ParticleSet) +
                                    sizeof(sim::FrontDiagnostics) + 16u + sizeof(sim::InjectionState) +
                                    sizeof(sim::RunTotals) + 24u + sizeof(thermal::EnergyBudget) + 8u +
                                    24u);  // stations: derived before each output, not in the file
  EXPECT_EQ(sizeof(thermal::EnergyBudget), 8 * 8u);
}

TEST(CheckpointTest, ThermalStateRoundTripsBitExact) {
  const auto dir = temp_dir("checkpoint_thermal");
  sim::State s = sample_state(20, 4, 23);
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(0, 1.2);
  s.theta.resize(s.phi.size());
  for (auto& v : s.theta) v = u(g);
  s.initial_energy = 0.75 + 1e-15;
  s.energy = {0.125, -0.3, 1e-3, 2e-17, {-0.1, 0, -0.2, 1e-9}};
  const std::string path = (dir / "t.h5").string();
  write_checkpoint(path, s, case_yaml, 1);
  expect_same_state(s, read_checkpoint(path).state);
  fs::remove_all(dir);
}

TEST(CheckpointTest, RoundTripIsBitExact) {
  const auto dir = temp_dir("checkpoint_roundtrip");
  const sim::State s = sample_state(20, 4, 23);
  const std::string path = (dir / checkpoint_file_name(s.step)).string();
  EXPECT_EQ(fs::path(path).filename(), "checkpoint_000160.h5");
  write_checkpoint(path, s, case_yaml, 3);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const CheckpointData d = read_checkpoint(path);
  EXPECT_EQ(d.format_version, checkpoint_format_version);
  EXPECT_EQ(d.threads, 3);
  EXPECT_EQ(d.case_yaml, case_yaml);
  EXPECT_FALSE(d.moldfill_version.empty());
  expect_same_state(s, d.state);
  // the generator continues where it stood
  auto g1 = s.injection.rng, g2 = d.state.injection.rng;
  EXPECT_EQ(g1(), g2());
  fs::remove_all(dir);
}

TEST(CheckpointTest, EmptyStateRoundTrips) {
  const auto dir = temp_dir("checkpoint_empty");
  const sim::State s;  // no filling, no particles, nothing solved yet
  const std::string path = (dir / "c.h5").string();
  write_checkpoint(path, s, "", 1);
  const CheckpointData d = read_checkpoint(path);
  expect_same_state(s, d.state);
  EXPECT_EQ(d.case_yaml, "");
  fs::remove_all(dir);
}

TEST(CheckpointTest, EqualStatesGiveEqualBytes) {
  const auto dir = temp_dir("checkpoint_bytes");
  const sim::State s = sample_state(20, 4, 23);
  write_checkpoint((dir / "a.h5").string(), s, case_yaml, 2);
  // HDF5 timestamps have a resolution of one second: a second later, the bytes must not change
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  write_checkpoint((dir / "b.h5").string(), s, case_yaml, 2);
  const std::string a = read_text(dir / "a.h5"), b = read_text(dir / "b.h5");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "checkpoints of equal states differ";
  // and a state read back writes the same bytes again
  write_checkpoint((dir / "c.h5").string(), read_checkpoint((dir / "a.h5").string()).state, case_yaml, 2);
  EXPECT_TRUE(read_text(dir / "c.h5") == a);
  fs::remove_all(dir);
}

void expect_refused(const std::string& path, const std::string& fragment) {
  try {
    (void)read_checkpoint(path);
    ADD_FAILURE() << "read_checkpoint accepted " << path;
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
  }
}

TEST(CheckpointTest, TruncatedFileIsRefused) {
  const auto dir = temp_dir("checkpoint_truncated");
  const sim::State s = sample_state(20, 4, 23);
  const fs::path good = dir / "good.h5";
  write_checkpoint(good.string(), s, case_yaml, 2);
  const std::string bytes = read_text(good);
  for (const std::size_t keep : {std::size_t{0}, std::size_t{100}, bytes.size() / 2, bytes.size() - 1}) {
    const fs::path bad = dir / ("cut_" + std::to_string(keep) + ".h5");
    write_bytes(bad, bytes.substr(0, keep));
    expect_refused(bad.string(), "corrupted");
  }
  expect_refused((dir / "missing.h5").string(), "does not exist");
  fs::remove_all(dir);
}

TEST(CheckpointTest, CorruptedFileIsRefusedOrHarmless) {
  // Flip one byte at a time across the file: either the file is refused, or (a byte HDF5 never
  // reads, e.g. padding) the state read is exactly the one written. Never a different state.
  const auto dir = temp_dir("checkpoint_corrupted");
  const sim::State s = sample_state(10, 2, 6);
  const fs::path good = dir / "good.h5";
  write_checkpoint(good.string(), s, case_yaml, 2);
  const std::string bytes = read_text(good);
  const fs::path bad = dir / "bad.h5";
  int refused = 0, harmless = 0;
  for (std::size_t pos = 0; pos < bytes.size(); pos += 53) {
    std::string b = bytes;
    b[pos] = static_cast<char>(b[pos] ^ 0x5a);
    write_bytes(bad, b);
    try {
      const CheckpointData d = read_checkpoint(bad.string());
      ++harmless;
      SCOPED_TRACE("flipped byte " + std::to_string(pos));
      expect_same_state(s, d.state);
      EXPECT_EQ(d.case_yaml, case_yaml);
      EXPECT_EQ(d.threads, 2);
      if (::testing::Test::HasFailure()) break;
    } catch (const std::runtime_error& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(refused, 0);
  std::printf("corrupted bytes: %d refused, %d harmless (never read)\n", refused, harmless);
  fs::remove_all(dir);
}

TEST(CheckpointTest, ChecksumNamesTheDataset) {
  const auto dir = temp_dir("checkpoint_checksum");
  sim::State s = sample_state(10, 2, 0);
  for (auto& v : s.phi) v = 0.125;  // a pattern to find in the raw bytes
  const fs::path good = dir / "good.h5";
  write_checkpoint(good.string(), s, case_yaml, 2);
  std::string b = read_text(good);
  const double needle = 0.125;
  const std::string pat(reinterpret_cast<const char*>(&needle), sizeof needle);
  const auto at = b.find(pat + pat + pat);
  ASSERT_NE(at, std::string::npos);
  b[at + 8 + 3] ^= 1;  // the second φ value
  write_bytes(dir / "bad.h5", b);
  expect_refused((dir / "bad.h5").string(), "dataset /phi fails its checksum");
  fs::remove_all(dir);
}

TEST(CheckpointTest, WriteFailureIsReportedAndLeavesNothing) {
  const auto dir = temp_dir("checkpoint_nowrite");
  const std::string path = (dir / "missing_dir" / "c.h5").string();
  try {
    write_checkpoint(path, sample_state(4, 2, 1), case_yaml, 2);
    ADD_FAILURE() << "write_checkpoint into a missing directory succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".tmp"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  fs::remove_all(dir);
}

TEST(CheckpointTest, OtherFormatVersionIsRefused) {
  const auto dir = temp_dir("checkpoint_version");
  const std::string path = (dir / "v.h5").string();
  write_checkpoint(path, sample_state(4, 2, 1), case_yaml, 2);
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
    ASSERT_GE(a, 0);
    const int v = checkpoint_format_version + 1;
    EXPECT_GE(H5Awrite(a, H5T_NATIVE_INT, &v), 0);
    H5Aclose(a);
    H5Fclose(f);
  }
  expect_refused(path, "format version " + std::to_string(checkpoint_format_version + 1));
  expect_refused(path, "reads format version " + std::to_string(checkpoint_format_version));
  fs::remove_all(dir);
}

TEST(CheckpointTest, WriterKeepsTheNewestAndDropsLaterOnes) {
  const auto dir = temp_dir("checkpoint_writer");
  CheckpointWriter w(dir.string(), case_yaml, 2, 3);
  sim::State s = sample_state(4, 2, 1);
  for (int step : {10, 20, 30, 40, 50}) {
    s.step = step;
    w.on_checkpoint(s);
  }
  auto list = list_checkpoints((dir / "checkpoints").string());
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].step, 30);
  EXPECT_EQ(list[2].step, 50);
  EXPECT_EQ(w.last_path(), (dir / "checkpoints" / "checkpoint_000050.h5").string());
  // a continuation from step 30 redoes 40 and 50: writing 40 removes the stale 50
  s.step = 40;
  w.on_checkpoint(s);
  list = list_checkpoints((dir / "checkpoints").string());
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list.back().step, 40);
  // --restart accepts the file, the run directory, the checkpoints directory and .../latest
  const std::string newest = (dir / "checkpoints" / "checkpoint_000040.h5").string();
  EXPECT_EQ(resolve_checkpoint_path(newest), newest);
  EXPECT_EQ(resolve_checkpoint_path(dir.string()), newest);
  EXPECT_EQ(resolve_checkpoint_path((dir / "checkpoints").string()), newest);
  EXPECT_EQ(resolve_checkpoint_path((dir / "checkpoints" / "latest").string()), newest);
  EXPECT_THROW(resolve_checkpoint_path((dir / "nothing").string()), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(CheckpointTest, PaperSizeMeasurement) {
  // The paper case: a 400 × 40 mold with 450 particles.
  const auto dir = temp_dir("checkpoint_paper");
  const sim::State s = sample_state(400, 40, 450);
  const std::string path = (dir / "paper.h5").string();
  const auto t0 = std::chrono::steady_clock::now();
  write_checkpoint(path, s, std::string(4000, '#'), 2);
  const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto t1 = std::chrono::steady_clock::now();
  const CheckpointData d = read_checkpoint(path);
  const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  expect_same_state(s, d.state);
  std::printf("paper-size checkpoint (400 x 40, 450 particles): %.2f MB, write %.1f ms, read %.1f ms\n",
              fs::file_size(path) / 1e6, 1e3 * write_s, 1e3 * read_s);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace moldfill::io
