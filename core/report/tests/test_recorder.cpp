#include <humanpt/report/recorder.hpp>

#include "temp_dir.hpp"

#include <humanpt/test/python_csv.hpp>
#include <humanpt/test/small_tmpfs.hpp>

#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/wait.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

using namespace humanpt;
using namespace humanpt::report;

namespace {

using Recorder = TempDir;
using ReadRecords = TempDir;

constexpr double kPrinted = 1e-6;  // values are written with %.6f

RecordRow row(std::uint64_t cycle, bool lost = false, bool truth = true, bool tip = true) {
  RecordRow r;
  r.t_s = 0.028 * cycle;
  r.cycle = cycle;
  r.n_sources = lost ? 0 : 3;
  r.flags = lost ? "lost|returning" : "ok";
  const double c = static_cast<double>(cycle);
  if (!lost) r.X_WG = StateVector{236.1321234 + c, 1248.772, -85.284, -2.598, -0.8831117, 179.9999994};
  if (!lost && tip) r.X_WP = StateVector{200.5, 1200.25, 40.125, -2.5, -0.75, -4.5};
  if (truth) r.true_X_WG = StateVector{236.132 + c, 1248.772, -85.284, -2.598, -0.883, -4.535};
  if (truth && tip) r.true_X_WP = StateVector{200.0, 1200.0, 40.0, -2.0, -1.0, -4.0};
  return r;
}

void expect_state_near(const std::optional<StateVector>& got, const std::optional<StateVector>& want) {
  ASSERT_EQ(got.has_value(), want.has_value());
  if (!want) return;
  const auto g = got->as_array(), w = want->as_array();
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(g[i], w[i], kPrinted) << "axis " << i;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string read_error(const std::string& path) {
  try {
    read_records(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no exception";
}

// Forks a child that records `n` rows and ends with `finish` (never running destructors).
std::vector<RecordRow> rows_after_child(const std::string& path, int n, void (*finish)()) {
  const pid_t pid = fork();
  if (pid == 0) {
    const rlimit no_core{0, 0};
    setrlimit(RLIMIT_CORE, &no_core);  // abort() must not leave a core file behind
    auto* rec = new StateRecorder(path, true, "child");
    for (int i = 0; i < n; ++i) rec->append(row(static_cast<std::uint64_t>(i)));
    finish();
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return read_records(path);
}

}  // namespace

TEST_F(Recorder, RoundTripKeepsValuesAndAbsentFields) {
  const std::vector<RecordRow> rows = {row(0), row(1, /*lost=*/true), row(2, false, /*truth=*/false), row(3)};
  {
    StateRecorder rec(file("r.csv"), /*with_tip=*/true, "experiment: static");
    for (const auto& r : rows) rec.append(r);
  }
  const auto back = read_records(file("r.csv"));
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    SCOPED_TRACE("row " + std::to_string(k));
    EXPECT_NEAR(back[k].t_s, rows[k].t_s, kPrinted);
    EXPECT_EQ(back[k].cycle, rows[k].cycle);
    EXPECT_EQ(back[k].n_sources, rows[k].n_sources);
    EXPECT_EQ(back[k].flags, rows[k].flags);
    expect_state_near(back[k].X_WG, rows[k].X_WG);
    expect_state_near(back[k].X_WP, rows[k].X_WP);
    expect_state_near(back[k].true_X_WG, rows[k].true_X_WG);
    expect_state_near(back[k].true_X_WP, rows[k].true_X_WP);
  }
}

TEST_F(Recorder, FileStartsWithTheHeaderAndTheSidecarHoldsMetadataAndColumns) {
  StateRecorder rec(file("r.csv"), /*with_tip=*/false, "config: a.yaml; experiment: circle");
  std::ifstream in(file("r.csv"));
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "t_s,cycle,n_sources,flags,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg,"
            "true_x_mm,true_y_mm,true_z_mm,true_yaw_deg,true_pitch_deg,true_roll_deg");
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(file("r.csv-metadata.json")));
  EXPECT_EQ(j["url"], "r.csv");
  EXPECT_EQ(j["metadata"], "config: a.yaml; experiment: circle");
  EXPECT_NE(j["angles"].get<std::string>().find("Rz(yaw) Ry(pitch) Rx(roll)"), std::string::npos);
  EXPECT_EQ(j["frame"].get<std::string>().rfind("W", 0), 0u);
  const auto& cols = j["tableSchema"]["columns"];
  ASSERT_EQ(cols.size(), 16u);
  EXPECT_EQ(cols[4]["name"], "x_mm");
  EXPECT_EQ(cols[4]["dc:description"], "measured x position of the TOB frame G in W, mm");
  EXPECT_EQ(cols[15]["dc:description"], "ground truth (simulator) of roll angle of the TOB frame G in W, deg");
  for (const auto& c : cols) EXPECT_FALSE(c["dc:description"].get<std::string>().empty()) << c["name"];
}

TEST_F(Recorder, ReplayColumnsSayToolAndPathAndReadBack) {
  const ColumnPrefixes replay{"tool_", "path_"};
  std::vector<RecordRow> rows = {row(0, false, true, false), row(1, false, true, false)};
  {
    StateRecorder rec(file("replay.csv"), false, "replay", replay);
    for (const auto& r : rows) rec.append(r);
    rec.close();
  }
  std::ifstream in(file("replay.csv"));
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "t_s,cycle,n_sources,flags,tool_x_mm,tool_y_mm,tool_z_mm,tool_yaw_deg,tool_pitch_deg,tool_roll_deg,"
            "path_x_mm,path_y_mm,path_z_mm,path_yaw_deg,path_pitch_deg,path_roll_deg");
  EXPECT_EQ(header.find("true_"), std::string::npos);
  const auto back = read_records(file("replay.csv"));
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    expect_state_near(back[k].X_WG, rows[k].X_WG);
    expect_state_near(back[k].true_X_WG, rows[k].true_X_WG);
  }
}

TEST_F(ReadRecords, ReadsTheEarlierFormatWithItsCommentLines) {
  // What StateRecorder wrote before the sidecar: a units line and a metadata line before the header.
  write_text(file("old.csv"),
             "# units: t_s in s; positions in mm; angles in deg, R = Rz(yaw) Ry(pitch) Rx(roll); frames in W\n"
             "# experiment: circle\n"
             "t_s,cycle,n_sources,flags,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n"
             "0.028000,1,3,ok,1.5,2,3,4,5,6\n");
  const auto back = read_records(file("old.csv"));
  ASSERT_EQ(back.size(), 1u);
  expect_state_near(back[0].X_WG, StateVector{1.5, 2, 3, 4, 5, 6});
  EXPECT_EQ(back[0].cycle, 1u);
}

TEST_F(Recorder, LoadsInPandasAndNumpyWithDefaultArguments) {
  if (!test::have_pandas()) GTEST_SKIP() << "python3-pandas / python3-numpy not installed";
  for (const bool tip : {false, true}) {
    const std::string f = file(tip ? "tip.csv" : "g.csv");
    {
      StateRecorder rec(f, tip, "experiment: circle");
      rec.append(row(0));
      rec.append(row(1, /*lost=*/true));
      rec.append(row(2));
      rec.close();
    }
    const test::PythonCsv py = test::load_with_pandas_and_numpy(f);
    ASSERT_TRUE(py.ok) << py.error;
    std::string want;
    for (const auto& c : record_columns(tip)) want += (want.empty() ? "" : ",") + c;
    EXPECT_EQ(py.columns, want);
    EXPECT_EQ(py.pandas_rows, 3);
    EXPECT_EQ(py.numpy_rows, 3);
    EXPECT_TRUE(py.same_names);
  }
}

TEST_F(Recorder, TipColumnsExistOnlyWhenAskedFor) {
  const auto cols = record_columns(true);
  ASSERT_EQ(cols.size(), 4u + 4 * 6);
  EXPECT_EQ(cols[10], "xp_mm");
  EXPECT_EQ(cols[15], "rollp_deg");
  EXPECT_EQ(cols[22], "true_xp_mm");
  EXPECT_EQ(record_columns(false).size(), 4u + 2 * 6);
}

TEST_F(Recorder, MetadataNamesExperimentConfigAndDate) {
  const std::string m = recording_metadata("circle", "configs/sim.yaml");
  EXPECT_NE(m.find("experiment: circle"), std::string::npos);
  EXPECT_NE(m.find("config: configs/sim.yaml"), std::string::npos);
  EXPECT_NE(m.find("date: 20"), std::string::npos) << m;
}

TEST_F(Recorder, RowsAreInTheFileWhileTheRecorderIsStillOpen) {
  StateRecorder rec(file("r.csv"), true, "open");
  for (std::uint64_t i = 0; i < 5; ++i) rec.append(row(i));
  EXPECT_EQ(read_records(file("r.csv")).size(), 5u);
  EXPECT_EQ(rec.rows_written(), 5u);
}

TEST_F(Recorder, ChildThatCallsExitWithoutDestructorsLeavesEveryRow) {
  const auto rows = rows_after_child(file("r.csv"), 7, [] { _exit(0); });
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows.back().cycle, 6u);
}

TEST_F(Recorder, ChildThatAbortsLeavesEveryRow) {
  const auto rows = rows_after_child(file("r.csv"), 7, [] { std::abort(); });
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows.back().cycle, 6u);
}

TEST_F(Recorder, UnopenableFileThrowsInputErrorNamingThePath) {
  const std::string path = file("no/such/dir/r.csv");
  try {
    StateRecorder rec(path, false, "");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(Recorder, FlagsThatWouldBreakTheCsvAreRejected) {
  StateRecorder rec(file("r.csv"), false, "");
  RecordRow r = row(0);
  r.flags = "ok,partial";
  EXPECT_THROW(rec.append(r), std::invalid_argument);
}

TEST_F(Recorder, AppendAfterCloseIsALogicError) {
  StateRecorder rec(file("r.csv"), false, "");
  rec.close();
  EXPECT_THROW(rec.append(row(0)), std::logic_error);
}

TEST_F(ReadRecords, AcceptsAnyColumnOrderAndIgnoresExtraColumns) {
  write_text(file("f.csv"),
             "# other tool\nroll_deg,note,x_mm,t_s,pitch_deg,z_mm,yaw_deg,y_mm\n"
             "3, a ,1,0.5,2.5,-7,9,4\n\n,b,,1.0,,,,\n");
  const auto rows = read_records(file("f.csv"));
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_TRUE(rows[0].X_WG);
  EXPECT_DOUBLE_EQ(rows[0].t_s, 0.5);
  EXPECT_DOUBLE_EQ(rows[0].X_WG->x_mm, 1);
  EXPECT_DOUBLE_EQ(rows[0].X_WG->y_mm, 4);
  EXPECT_DOUBLE_EQ(rows[0].X_WG->z_mm, -7);
  EXPECT_DOUBLE_EQ(rows[0].X_WG->yaw_deg, 9);
  EXPECT_DOUBLE_EQ(rows[0].X_WG->pitch_deg, 2.5);
  EXPECT_DOUBLE_EQ(rows[0].X_WG->roll_deg, 3);
  EXPECT_EQ(rows[0].cycle, 0u);  // no cycle column: the row index
  EXPECT_EQ(rows[0].n_sources, -1);
  EXPECT_FALSE(rows[1].X_WG.has_value());  // all six empty: lost
}

TEST_F(ReadRecords, MissingColumnNamesPathLineAndColumn) {
  write_text(file("f.csv"), "# c\nt_s,x_mm,y_mm,z_mm,yaw_deg,roll_deg\n0,1,2,3,4,5\n");
  EXPECT_EQ(read_error(file("f.csv")), file("f.csv") + ":2: missing required column 'pitch_deg'");
}

TEST_F(ReadRecords, NonNumericValueNamesLineColumnAndText) {
  write_text(file("f.csv"), "t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,1,2,3,4,5,6\n0,1,2,abc,4,5,6\n");
  EXPECT_EQ(read_error(file("f.csv")), file("f.csv") + ":3: column 'z_mm': expected a number in [-1000000, 1000000], got 'abc'");
}

// NaN, infinity, an overflow and a finite but absurd 1e308 (whose square is inf: the path maths turned
// it into -nan segments) are refused at their line, with the column and what was expected.
TEST_F(ReadRecords, NonFiniteOrOutOfRangeValuesAreRefusedAtTheirLine) {
  const std::string head = "t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,1,2,3,4,5,6\n";
  const struct { const char* row; const char* message; } cases[] = {
      {"1,nan,2,3,4,5,6", ":3: column 'x_mm': expected a number in [-1000000, 1000000], got 'nan'"},
      {"1,1,-inf,3,4,5,6", ":3: column 'y_mm': expected a number in [-1000000, 1000000], got '-inf'"},
      {"1,1,2,1e308,4,5,6", ":3: column 'z_mm': expected a number in [-1000000, 1000000], got '1e308'"},
      {"1,1,2,3,1e400,5,6", ":3: column 'yaw_deg': expected a number in [-10000, 10000], got '1e400'"},
      {"1,1,2,3,4,5,20000", ":3: column 'roll_deg': expected a number in [-10000, 10000], got '20000'"},
      {"inf,1,2,3,4,5,6", ":3: column 't_s': expected a number in [0, 10000000], got 'inf'"},
      // finite but absurd, found by scripts/nonfinite_sweep.sh (accepted before)
      {"1e308,1,2,3,4,5,6", ":3: column 't_s': expected a number in [0, 10000000], got '1e308'"},
      {"-1,1,2,3,4,5,6", ":3: column 't_s': expected a number in [0, 10000000], got '-1'"},
  };
  for (const auto& c : cases) {
    write_text(file("f.csv"), head + c.row + "\n");
    EXPECT_EQ(read_error(file("f.csv")), file("f.csv") + c.message) << c.row;
  }
  // The limits themselves and a tiny value that underflows to 0 are fine.
  write_text(file("f.csv"), head + "1,1e6,-1e6,1e-320,1e4,-1e4,0\n");
  const auto rows = read_records(file("f.csv"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rows[1].X_WG->x_mm, 1e6);
  EXPECT_DOUBLE_EQ(rows[1].X_WG->pitch_deg, -1e4);
}

TEST_F(ReadRecords, WrongFieldCountNamesTheLine) {
  write_text(file("f.csv"), "t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,1,2,3,4,5\n");
  EXPECT_EQ(read_error(file("f.csv")), file("f.csv") + ":2: expected 7 fields, found 6");
}

TEST_F(ReadRecords, PartlyEmptyStateIsAnError) {
  write_text(file("f.csv"), "t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,1,,3,4,5,6\n");
  EXPECT_EQ(read_error(file("f.csv")),
            file("f.csv") + ":2: column 'y_mm': empty while other values of the state are set");
}

TEST_F(ReadRecords, MissingFileNamesThePath) {
  EXPECT_NE(read_error(file("none.csv")).find(file("none.csv") + ": cannot open"), std::string::npos);
}

// The recorder keeps its flush-per-line design; on a full disk the failed line is an InputError with the
// path and the OS reason (the lines before it are in the file), never a silent loss.
TEST(StateRecorderFullDisk, FailedWriteNamesThePathAndTheReason) {
  humanpt::test::SmallTmpfs fs("64k");
  HUMANPT_REQUIRE_TMPFS(fs);
  const std::string path = fs.file("states.csv");
  StateRecorder rec(path, false, "full disk test");
  RecordRow row;
  row.flags = "ok";
  row.X_WG = StateVector{1, 2, 3, 4, 5, 6};
  rec.append(row);
  fs.fill();
  try {
    for (int i = 0; i < 1000; ++i) rec.append(row);  // the page cache may take a line or two
    FAIL() << "no write failed on a full disk";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": write failed: No space left on device; the file keeps the ", 0), 0u)
        << e.what();
  }
  EXPECT_THROW(rec.append(row), InputError);  // nothing more is recorded after a failed write
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\n0.000000,0,0,ok,1.000000,2.000000,3.000000"), std::string::npos) << "the first row is kept";
  EXPECT_EQ(text.back(), '\n') << "the file was cut back to its last whole row";
  // A recording that cannot even get its sidecar and header out is refused and leaves no file.
  const std::string other = fs.file("other.csv");
  try {
    StateRecorder second(other, false, "");
    FAIL() << "header written on a full disk";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), other + "-metadata.json: cannot write: No space left on device");
  }
  EXPECT_FALSE(std::filesystem::exists(other));
  EXPECT_FALSE(std::filesystem::exists(other + "-metadata.json"));
}
