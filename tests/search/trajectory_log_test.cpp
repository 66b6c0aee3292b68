// Tests of the HDF5 trajectory log: round trips of the mesh, steps and
// candidates; readability of a live and of a killed run; SHA-256; and the
// errors of the writer and the reader.
#include "search/trajectory_log.h"

#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framework/core/error.h"
#include "test_support.h"

namespace tailor::search {
namespace {

namespace fs = std::filesystem;
using tailor::testing::scratch_dir;
using tailor::testing::write_text;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RunInfo run_info() {
  return {.input_path = "models/torus2.obj",
          .input_sha256 = sha256_hex("mesh bytes"),
          .input_vertices = 6,
          .input_faces = 8,
          .genus = 2,
          .boundaries = 0,
          .config_json = R"({"search":"greedy","max_steps":10})"};
}

// An octahedron, then the same with `extra` vertices appended (faces fanned
// onto the first ones): enough for the log, which does not check topology.
std::vector<Eigen::Vector3d> positions(int extra = 0) {
  std::vector<Eigen::Vector3d> p = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                    {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (int i = 0; i < extra; ++i) p.emplace_back(0.5 + i, 0.25 * i, -0.125 * i);
  return p;
}

std::vector<std::array<int, 3>> faces(int extra = 0) {
  std::vector<std::array<int, 3>> f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                       {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int i = 0; i < extra; ++i) f.push_back({0, 2, 6 + i});
  return f;
}

StepRecord step(int index, int salt) {
  StepRecord s;
  s.index = index;
  s.cycles = {{0, 2, 4}, {1, 3, 5, 0 + salt % 2}, {4, 5, 2, 3, 1}};
  s.cycle_costs = {1.5 + salt, 2.25, 3.0 / (1 + salt)};
  s.total_cost = s.cycle_costs[0] + s.cycle_costs[1] + s.cycle_costs[2];
  s.move = index == 0 ? StepKind::Init : (index % 2 ? StepKind::A : StepKind::S);
  s.moved_cycle = index == 0 ? -1 : index % 3;
  s.alternative = index == 0 ? -1 : salt;
  s.parent = index - 1;
  s.seconds = 0.125 * (index + 1);
  s.elapsed = 1.0 + index;
  s.pants = {{SlotRecord{.cycle = 0, .side = 1}, SlotRecord{.cycle = 1, .side = 1},
              SlotRecord{.cycle = 2, .side = -1}},
             {SlotRecord{.cycle = 0, .side = -1}, SlotRecord{.cycle = 1, .side = -1},
              SlotRecord{.cycle = 2, .side = 1}}};
  return s;
}

std::vector<CandidateRecord> candidates(int from_step, int n) {
  static const Outcome outcomes[] = {Outcome::Rejected, Outcome::Failed, Outcome::Visited,
                                     Outcome::Accepted, Outcome::Lookahead};
  std::vector<CandidateRecord> rows;
  for (int i = 0; i < n; ++i) {
    const Outcome outcome = outcomes[i % 5];
    rows.push_back({.step = from_step,
                    .cycle = i % 3,
                    .move = i % 2 ? StepKind::S : StepKind::A,
                    .alternative = i,
                    .cost = outcome == Outcome::Failed ? kNaN : 10.0 - 0.5 * i,
                    .seconds = 0.01 * (i + 1),
                    .outcome = outcome});
  }
  return rows;
}

void expect_step_eq(const LoggedStep& got, const StepRecord& want) {
  EXPECT_EQ(got.cycles, want.cycles);
  EXPECT_EQ(got.cycle_costs, want.cycle_costs);
  EXPECT_EQ(got.pants, want.pants);
  EXPECT_EQ(got.total_cost, want.total_cost);
  EXPECT_EQ(got.move, want.move);
  EXPECT_EQ(got.moved_cycle, want.moved_cycle);
  EXPECT_EQ(got.alternative, want.alternative);
  EXPECT_EQ(got.parent, want.parent);
  EXPECT_EQ(got.seconds, want.seconds);
  EXPECT_EQ(got.elapsed, want.elapsed);
}

void expect_candidates_eq(const std::vector<CandidateRecord>& got,
                          const std::vector<CandidateRecord>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    SCOPED_TRACE("candidate " + std::to_string(i));
    EXPECT_EQ(got[i].step, want[i].step);
    EXPECT_EQ(got[i].cycle, want[i].cycle);
    EXPECT_EQ(got[i].move, want[i].move);
    EXPECT_EQ(got[i].alternative, want[i].alternative);
    if (std::isnan(want[i].cost))
      EXPECT_TRUE(std::isnan(got[i].cost));
    else
      EXPECT_EQ(got[i].cost, want[i].cost);
    EXPECT_EQ(got[i].seconds, want[i].seconds);
    EXPECT_EQ(got[i].outcome, want[i].outcome);
  }
}

// Expects `f` to throw ReadError whose message contains every fragment.
template <typename F>
void expect_read_error(F&& f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "no ReadError";
  } catch (const ReadError& e) {
    for (const auto& frag : fragments)
      EXPECT_NE(std::string(e.what()).find(frag), std::string::npos)
          << "'" << e.what() << "' lacks '" << frag << "'";
  }
}

TEST(TrajectoryLog, RoundTripsMeshStepsAndCandidates) {
  const std::string path = (scratch_dir("log") / "run.h5").string();
  const std::vector<StepRecord> steps = {step(0, 0), step(1, 1), step(2, 2)};
  std::vector<CandidateRecord> all;
  {
    TrajectoryLog log(path, run_info());
    log.write_mesh(positions(), faces());
    log.append_step(steps[0]);
    for (int s = 1; s < 3; ++s) {
      const auto rows = candidates(s - 1, 5 + s);
      log.append_candidates(rows);
      all.insert(all.end(), rows.begin(), rows.end());
      log.write_mesh(positions(s), faces(s));
      log.append_step(steps[s]);
    }
    log.append_candidates({});  // no-op
    EXPECT_EQ(log.steps_written(), 3);
    EXPECT_EQ(log.candidates_written(), static_cast<long long>(all.size()));
    log.finish(2, steps[2].total_cost, SearchStatus::Converged);
  }
  const TrajectoryContents c = read_trajectory_mesh(path);
  EXPECT_EQ(c.positions, positions(2));
  EXPECT_EQ(c.faces, faces(2));
  EXPECT_EQ(c.n_steps, 3);
  EXPECT_EQ(c.config_json, run_info().config_json);
  EXPECT_EQ(c.genus, 2);
  EXPECT_EQ(c.boundaries, 0);
  EXPECT_EQ(c.input_path, "models/torus2.obj");
  EXPECT_EQ(c.input_sha256, sha256_hex("mesh bytes"));
  EXPECT_EQ(c.status, "converged");
  EXPECT_EQ(c.n_candidates, static_cast<long long>(all.size()));
  for (int s = 0; s < 3; ++s) {
    SCOPED_TRACE("step " + std::to_string(s));
    expect_step_eq(read_trajectory_step(path, s), steps[s]);
  }
  expect_candidates_eq(read_trajectory_candidates(path), all);
}

TEST(TrajectoryLog, MeshRewritesReplaceTheMesh) {
  const std::string path = (scratch_dir("log") / "mesh.h5").string();
  TrajectoryLog log(path, run_info());
  log.write_mesh(positions(300), faces(300));
  EXPECT_EQ(read_trajectory_mesh(path).positions.size(), 306u);
  log.write_mesh(positions(5000), faces(5000));  // grows past the first chunk
  const auto big_size = fs::file_size(path);
  log.write_mesh(positions(5000), faces(5000));  // rewriting in place does not grow the file
  EXPECT_EQ(fs::file_size(path), big_size);
  log.write_mesh(positions(2), faces(1));  // and a smaller mesh replaces it too
  const TrajectoryContents c = read_trajectory_mesh(path);
  EXPECT_EQ(c.positions, positions(2));
  EXPECT_EQ(c.faces, faces(1));
  EXPECT_EQ(c.n_steps, 0);
  EXPECT_EQ(c.status, "running");
}

TEST(TrajectoryLog, StepsWithoutCyclesAndLargeSteps) {
  const std::string path = (scratch_dir("log") / "shapes.h5").string();
  // A sphere with three boundaries: no cycles, one pants of three boundaries.
  StepRecord empty;
  empty.pants = {{SlotRecord{.boundary = 0}, SlotRecord{.boundary = 1}, SlotRecord{.boundary = 2}}};
  // Long cycles: large datasets are chunked and compressed.
  StepRecord large = step(1, 3);
  large.cycles.assign(3, {});
  for (int c = 0; c < 3; ++c)
    for (int v = 0; v < 4000; ++v) large.cycles[c].push_back((v * 7 + c) % 5006);
  large.pants.assign(700, large.pants[0]);
  {
    TrajectoryLog log(path, run_info());
    log.write_mesh(positions(5000), faces(10));
    log.append_step(empty);
    log.append_step(large);
  }
  const LoggedStep e = read_trajectory_step(path, 0);
  EXPECT_TRUE(e.cycles.empty());
  EXPECT_TRUE(e.cycle_costs.empty());
  EXPECT_EQ(e.pants, empty.pants);
  EXPECT_EQ(e.move, StepKind::Init);
  expect_step_eq(read_trajectory_step(path, 1), large);
  EXPECT_EQ(read_trajectory_mesh(path).status, "aborted");  // destroyed without finish()
}

TEST(TrajectoryLog, StepFacesAreStoredAndSharedWhileUnchanged) {
  const std::string path = (scratch_dir("log") / "faces.h5").string();
  std::vector<StepRecord> steps = {step(0, 0), step(1, 1), step(2, 2), step(3, 3)};
  steps[0].faces = faces(400);
  steps[1].faces = faces(400);  // unchanged: a hard link to step 0's dataset
  steps[2].faces = faces(401);  // refined
  // steps[3] stores none
  std::uintmax_t size_after_step0 = 0, size_after_step1 = 0;
  {
    TrajectoryLog log(path, run_info());
    log.write_mesh(positions(401), faces(401));
    log.append_step(steps[0]);
    size_after_step0 = fs::file_size(path);
    log.append_step(steps[1]);
    size_after_step1 = fs::file_size(path);
    log.append_step(steps[2]);
    log.append_step(steps[3]);
    log.finish(3, steps[3].total_cost, SearchStatus::Converged);
  }
  EXPECT_LT(size_after_step1 - size_after_step0, 4000u);  // far less than 406 faces
  for (int s = 0; s < 4; ++s) {
    SCOPED_TRACE("step " + std::to_string(s));
    const LoggedStep got = read_trajectory_step(path, s);
    expect_step_eq(got, steps[s]);
    EXPECT_EQ(got.faces, steps[s].faces);
  }
}

TEST(TrajectoryLog, ReadableInProcessWhileTheWriterIsOpen) {
  const std::string path = (scratch_dir("log") / "live.h5").string();
  TrajectoryLog log(path, run_info());
  log.write_mesh(positions(), faces());
  log.append_step(step(0, 0));
  log.append_candidates(candidates(0, 4));
  expect_step_eq(read_trajectory_step(path, 0), step(0, 0));
  EXPECT_EQ(read_trajectory_mesh(path).n_candidates, 4);
  log.append_step(step(1, 1));
  EXPECT_EQ(read_trajectory_mesh(path).n_steps, 2);
  expect_step_eq(read_trajectory_step(path, 1), step(1, 1));
}

// A writer in another process: its log is readable while it runs (after each
// flush) and keeps its history when it is killed without closing the file.
TEST(TrajectoryLog, ReadableWhileAnotherProcessWritesAndAfterItIsKilled) {
  const std::string path = (scratch_dir("log") / "killed.h5").string();
  int to_parent[2], to_child[2];
  ASSERT_EQ(pipe(to_parent), 0);
  ASSERT_EQ(pipe(to_child), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the writer; it must not return into the test runner
    close(to_parent[0]);
    close(to_child[1]);
    int code = 0;
    try {
      char c = 0;
      TrajectoryLog log(path, run_info());
      log.write_mesh(positions(), faces());
      log.append_step(step(0, 0));
      log.append_candidates(candidates(0, 6));
      log.append_step(step(1, 1));
      if (write(to_parent[1], "1", 1) != 1 || read(to_child[0], &c, 1) != 1) _exit(4);
      log.write_mesh(positions(1), faces(1));
      log.append_step(step(2, 2));
      if (write(to_parent[1], "2", 1) != 1) _exit(4);
      if (read(to_child[0], &c, 1) != 1) _exit(5);  // killed while waiting here
    } catch (...) {
      code = 3;
    }
    _exit(code);
  }
  close(to_parent[1]);
  close(to_child[0]);
  struct Reap {  // kills and reaps the writer however the test ends
    pid_t pid;
    ~Reap() {
      if (pid <= 0) return;
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  } reap{pid};
  char c = 0;
  ASSERT_EQ(read(to_parent[0], &c, 1), 1);
  ASSERT_EQ(c, '1');
  {
    const TrajectoryContents live = read_trajectory_mesh(path);
    EXPECT_EQ(live.n_steps, 2);
    EXPECT_EQ(live.status, "running");
    EXPECT_EQ(live.positions, positions());
    expect_step_eq(read_trajectory_step(path, 1), step(1, 1));
    expect_candidates_eq(read_trajectory_candidates(path), candidates(0, 6));
  }
  ASSERT_EQ(write(to_child[1], "g", 1), 1);
  ASSERT_EQ(read(to_parent[0], &c, 1), 1);
  ASSERT_EQ(c, '2');
  kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status));
  reap.pid = 0;  // reaped already
  close(to_parent[0]);
  close(to_child[1]);

  const TrajectoryContents after = read_trajectory_mesh(path);
  EXPECT_EQ(after.n_steps, 3);
  EXPECT_EQ(after.status, "running");  // it never finished
  EXPECT_EQ(after.positions, positions(1));
  EXPECT_EQ(after.faces, faces(1));
  for (int s = 0; s < 3; ++s) expect_step_eq(read_trajectory_step(path, s), step(s, s));
}

TEST(TrajectoryLog, Sha256KnownVectors) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  const std::string million(1000000, 'a');
  const std::string million_digest =
      "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0";
  EXPECT_EQ(sha256_hex(million), million_digest);
  // Fed in uneven pieces, the digest is the same.
  Sha256 h;
  for (std::size_t at = 0, piece = 1; at < million.size(); at += piece, piece = piece * 3 % 997)
    h.update(std::string_view(million).substr(at, piece));
  EXPECT_EQ(h.hex_digest(), million_digest);
  // Lengths around the padding boundary (55, 56, 63, 64 bytes) agree between
  // one-shot and byte-by-byte hashing.
  for (std::size_t n : {55u, 56u, 57u, 63u, 64u, 65u, 119u, 120u}) {
    const std::string s(n, 'x');
    Sha256 bytewise;
    for (char ch : s) bytewise.update(&ch, 1);
    EXPECT_EQ(bytewise.hex_digest(), sha256_hex(s)) << n;
  }
  const fs::path file = scratch_dir("sha") / "abc.txt";
  write_text(file, "abc");
  EXPECT_EQ(sha256_of_file(file.string()),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  write_text(file, million);
  EXPECT_EQ(sha256_of_file(file.string()), million_digest);
  expect_read_error([&] { sha256_of_file((file.parent_path() / "missing").string()); },
                    {"missing"});
}

TEST(TrajectoryLog, ReaderErrors) {
  const fs::path dir = scratch_dir("errors");
  const std::string missing = (dir / "missing.h5").string();
  expect_read_error([&] { read_trajectory_mesh(missing); }, {missing, "no such file"});
  expect_read_error([&] { read_trajectory_step(missing, 0); }, {missing, "no such file"});

  const fs::path text = dir / "not.h5";
  write_text(text, "this is not HDF5\n");
  expect_read_error([&] { read_trajectory_mesh(text.string()); }, {text.string(), "not an HDF5"});
  expect_read_error([&] { read_trajectory_mesh(dir.string()); }, {"directory"});

  const std::string path = (dir / "two.h5").string();
  {
    TrajectoryLog log(path, run_info());
    log.write_mesh(positions(), faces());
    log.append_step(step(0, 0));
    log.append_step(step(1, 1));
    log.finish(1, 3.0, SearchStatus::MaxSteps);
  }
  expect_read_error([&] { read_trajectory_step(path, 2); }, {path, "no step 2", "0..1"});
  expect_read_error([&] { read_trajectory_step(path, -1); }, {path, "no step -1"});
  EXPECT_NO_THROW(read_trajectory_step(path, 1));

  const std::string no_mesh = (dir / "nomesh.h5").string();
  { TrajectoryLog log(no_mesh, run_info()); }
  expect_read_error([&] { read_trajectory_mesh(no_mesh); }, {no_mesh, "no /mesh/vertices"});
  expect_read_error([&] { read_trajectory_step(no_mesh, 0); }, {"no steps"});
}

// Indices read back are range-checked at read time (issue 31): a boundary
// loop through a vertex the mesh lacks, a cycle slot without a side of +-1.
TEST(TrajectoryLog, ReaderRefusesIndicesOutOfRange) {
  const fs::path dir = scratch_dir("indices");
  const std::string loops = (dir / "loops.h5").string();
  {
    TrajectoryLog log(loops, run_info());
    log.write_mesh(positions(), faces());
    log.write_boundary_loops(0, {{0, 2, 4}, {1, 99}});
    log.append_step(step(0, 0));
  }
  expect_read_error([&] { read_trajectory_mesh(loops); },
                    {loops, "/mesh/boundary_vertices", "vertex 99 of 6"});
  const std::string sides = (dir / "sides.h5").string();
  {
    TrajectoryLog log(sides, run_info());
    log.write_mesh(positions(), faces());
    StepRecord bad = step(0, 0);
    bad.pants[1][2].side = 2;
    log.append_step(bad);
  }
  expect_read_error([&] { read_trajectory_step(sides, 0); },
                    {sides, "pants 1 slot 2 is (cycle 2, side 2, boundary -1)"});
}

TEST(TrajectoryLog, WriterErrorsNameTheProblemAndKeepTheLogUsable) {
  const fs::path dir = scratch_dir("writer");
  const std::string bad = (dir / "no" / "such" / "dir" / "run.h5").string();
  try {
    TrajectoryLog log(bad, run_info());
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }

  const std::string path = (dir / "run.h5").string();
  TrajectoryLog log(path, run_info());
  EXPECT_THROW(log.write_mesh(positions(), {{0, 1, 6}}), std::runtime_error);
  EXPECT_THROW(log.append_step(step(1, 1)), std::runtime_error);  // out of order
  StepRecord bad_costs = step(0, 0);
  bad_costs.cycle_costs.pop_back();
  EXPECT_THROW(log.append_step(bad_costs), std::runtime_error);
  StepRecord bad_slot = step(0, 0);
  bad_slot.pants[0][1] = SlotRecord{.cycle = 7, .side = 1};
  EXPECT_THROW(log.append_step(bad_slot), std::runtime_error);
  auto rows = candidates(0, 2);
  rows[1].outcome = static_cast<Outcome>(42);
  EXPECT_THROW(log.append_candidates(rows), std::runtime_error);
  rows[1].outcome = Outcome::Accepted;
  rows[0].move = StepKind::Init;
  EXPECT_THROW(log.append_candidates(rows), std::runtime_error);

  // None of that was written; the log goes on.
  log.write_mesh(positions(), faces());
  log.append_step(step(0, 0));
  log.append_candidates(candidates(0, 3));
  log.finish(0, step(0, 0).total_cost, SearchStatus::Converged);
  EXPECT_EQ(read_trajectory_mesh(path).n_steps, 1);
  EXPECT_EQ(read_trajectory_candidates(path).size(), 3u);
}

}  // namespace
}  // namespace tailor::search
