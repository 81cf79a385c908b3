// The sweep (map/sweep.h): pieces of chains, a cell that throws, and cells that do not
// depend on the number of threads, on the order of the pieces or on a resume.
#include "map/sweep.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/map/small_sweep.h"

namespace gaitopt {
namespace {

// A small sweep (small_sweep.h) in this test's folder.
SweepSpec SmallSweep(const std::string& name, std::vector<double> speeds, std::vector<double> steps) {
  return gaitopt::SmallSweep("gaitopt_sweep_test", name, std::move(speeds), std::move(steps));
}

TEST(SweepTest, PiecesCoverEveryCellOnceSlowestSpeedsFirst) {
  SweepSpec spec = SmallSweep("pieces", std::vector<double>(10, 1.0), {0.5, 1.0});
  spec.piece_length = 4;
  const std::vector<SweepPiece> pieces = SweepPieces(spec);
  const std::vector<std::array<int, 3>> expected = {{0, 0, 4}, {1, 0, 4},  {0, 4, 8},
                                                    {1, 4, 8}, {0, 8, 10}, {1, 8, 10}};
  ASSERT_EQ(pieces.size(), expected.size());
  for (size_t k = 0; k < pieces.size(); ++k) {
    EXPECT_EQ(pieces[k].chain, expected[k][0]);
    EXPECT_EQ(pieces[k].first, expected[k][1]);
    EXPECT_EQ(pieces[k].end, expected[k][2]);
  }
  spec.piece_length = 0;  // whole chains
  ASSERT_EQ(SweepPieces(spec).size(), 2u);
  EXPECT_EQ(SweepPieces(spec)[1].end, 10);
}

// A cell whose solver throws (here: a speed ValidateProblem refuses) is a failed cell that says
// why; the chain goes on from its last converged cell.
TEST(SweepTest, ASolverExceptionIsAFailedCellAndTheChainGoesOn) {
  const SweepSpec spec = SmallSweep("throws", {0.4, -1.0, 0.5}, {0.5});
  const std::vector<SweepCell> cells = RunSweep(spec, nullptr);
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_EQ(cells[0].status, SolveStatus::kConverged);
  EXPECT_EQ(cells[1].status, SolveStatus::kFailed);
  EXPECT_NE(cells[1].error.find("speed = -1"), std::string::npos) << cells[1].error;
  ASSERT_EQ(cells[2].status, SolveStatus::kConverged);
  ExpectSameCell(cells[2], SolveCell(spec, 0, 2, cells[0]));
  // The answer is the optimiser's (one grid: its C, with no error), and survives the cells file
  // exactly, as the rest of a cell, an error too.
  EXPECT_EQ(cells[2].answer_source, std::string("C (finest grid)"));
  EXPECT_EQ(cells[2].answer, cells[2].cost);
  EXPECT_FALSE(cells[2].answer_error.has_value());
  SweepCell with_error = cells[2];
  with_error.answer_error = 1.25e-7;
  ExpectSameCell(SweepCellFromJson(SweepCellJson(with_error)), with_error);
  ExpectSameCell(SweepCellFromJson(SweepCellJson(cells[2])), cells[2]);
  // The error survives the cells file, so a resumed map reports it too.
  const SweepCell back = SweepCellFromJson(SweepCellJson(cells[1]));
  EXPECT_EQ(back.error, cells[1].error);
  EXPECT_EQ(back.status, SolveStatus::kFailed);
}

// Pieces of 3 on 7 speeds: the same cells on 1 and 3 threads; a piece's first cell is solved
// without a neighbour, the next from it.
TEST(SweepTest, CellsDependOnThePieceLengthOnlyNotOnThreads) {
  const std::vector<double> speeds = {0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  SweepSpec one = SmallSweep("threads1", speeds, {0.5, 0.8});
  SweepSpec three = SmallSweep("threads3", speeds, {0.5, 0.8});
  one.piece_length = three.piece_length = 3;
  one.jobs = 1;
  three.jobs = 3;
  const std::vector<SweepCell> a = RunSweep(one, nullptr);
  const std::vector<SweepCell> b = RunSweep(three, nullptr);
  ASSERT_EQ(a.size(), 14u);
  ASSERT_EQ(b.size(), 14u);
  for (size_t k = 0; k < a.size(); ++k) ExpectSameCell(a[k], b[k]);
  // Chain 1, speeds 3..5 are a piece: its first cell has no neighbour, its second starts from it.
  const SweepCell& first = a[7 + 3];
  ExpectSameCell(first, SolveCell(one, 1, 3, std::nullopt));
  ASSERT_EQ(first.status, SolveStatus::kConverged);
  ExpectSameCell(a[7 + 4], SolveCell(one, 1, 4, first));
  EXPECT_GT(first.core_seconds, 0);
}

// A sweep cut short (whole lines and half a line) and run again has the uninterrupted cells; a
// file of another piece length is not resumed.
TEST(SweepTest, AResumedSweepHasTheUninterruptedCells) {
  SweepSpec spec = SmallSweep("resume", {0.4, 0.5, 0.6, 0.7}, {0.5, 0.9});
  spec.piece_length = 2;
  const std::vector<SweepCell> whole = RunSweep(spec, nullptr);
  std::vector<std::string> lines;
  {
    std::ifstream in(spec.cells_path);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 9u);  // the header and 8 cells
  {
    std::ofstream out(spec.cells_path, std::ios::trunc);
    for (int k = 0; k < 4; ++k) out << lines[k] << "\n";
    out << lines[4].substr(0, lines[4].size() / 2);  // killed while writing
  }
  int resumed = -1;
  const std::vector<SweepCell> again = RunSweep(spec, [&](const SweepProgress& p) {
    if (resumed < 0) resumed = p.resumed;
  });
  EXPECT_EQ(resumed, 3);
  ASSERT_EQ(again.size(), whole.size());
  for (size_t k = 0; k < whole.size(); ++k) ExpectSameCell(whole[k], again[k]);

  SweepSpec other = spec;
  other.piece_length = 0;
  EXPECT_THROW(RunSweep(other, nullptr), std::runtime_error);
}

// A cells file of other options is refused with a message naming each option that differs, its
// value in the file and in this run (the command layer names them by their flags).
TEST(SweepTest, ARefusedResumeNamesTheOptionThatDiffers) {
  const SweepSpec spec = SmallSweep("refused", {0.5}, {0.5});
  RunSweep(spec, nullptr);
  const auto message = [&](const SweepSpec& other) {
    try {
      RunSweep(other, nullptr);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("not refused");
  };
  SweepSpec knots = spec;
  knots.solve.intervals = {8, 16};
  EXPECT_NE(message(knots).find("holds a sweep of other options (knots: [8] there, [8,16] here)"),
            std::string::npos)
      << message(knots);
  SweepSpec slope = spec;
  slope.base.slope = 0.1;
  EXPECT_NE(message(slope).find("(slope: unset there, 0.1 here)"), std::string::npos) << message(slope);
  SweepSpec seed = spec;
  seed.solve.seed = 7;
  EXPECT_NE(message(seed).find("(seed: 1 there, 7 here)"), std::string::npos) << message(seed);
}

// SolveOptions::stop set after the first cell (from the progress call, so exactly there): the sweep
// throws Interrupted, the file holds that one cell and nothing of the abandoned one, and the sweep
// resumed without the flag has the uninterrupted cells.
TEST(SweepTest, AStoppedSweepKeepsItsFinishedCellsAndResumes) {
  const SweepSpec whole_spec = SmallSweep("unstopped", {0.4, 0.5, 0.6}, {0.5, 0.9});
  const std::vector<SweepCell> whole = RunSweep(whole_spec, nullptr);
  std::atomic<bool> stop{false};
  SweepSpec spec = SmallSweep("stopped", {0.4, 0.5, 0.6}, {0.5, 0.9});
  spec.solve.stop = &stop;
  EXPECT_THROW(RunSweep(spec, [&](const SweepProgress& p) { stop = p.done >= 1; }), Interrupted);
  EXPECT_EQ(ReadSweepCells(spec).size(), 1u);
  stop = false;
  const std::vector<SweepCell> again = RunSweep(spec, nullptr);
  ASSERT_EQ(again.size(), whole.size());
  for (size_t k = 0; k < whole.size(); ++k) ExpectSameCell(whole[k], again[k]);
}

}  // namespace
}  // namespace gaitopt
