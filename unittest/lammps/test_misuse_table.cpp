/* The misuse table: every case of every unittest/lammps/misuse/*.cases file (format in
   misuse/README.md) is one test, Misuse/Table.<case name>, run in a fresh LAMMPS instance
   with its log in a temporary file:
     expect error S    the commands stop with a LAMMPS ERROR whose message contains S
     expect warning S  they run through, the log has a "WARNING:" line containing S, and
                       pe and ke are finite
     expect ok         they run through, pe and ke are finite, and no "WARNING:" line names
                       PDFRAC (contains "pd/", "PD_" or "PDFRAC")
   Misuse.Summary counts the cases per file and expectation and fails on a malformed file.

   The cases are registered programmatically (testing::RegisterTest), one fixture object per
   case value, rather than through TEST_P: gtest_discover_tests (CMake 3.25) keeps
   "# GetParam() = ..." in the ctest name of a TEST_P with named values, and with numbered
   values a case edited without a rebuild would run under another case's name. */

#include "lmp_fixture.h"

#include "exceptions.h"
#include "input.h"
#include "lammps.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <map>
#include <string>
#include <unistd.h>
#include <vector>

#ifndef PDFRAC_MISUSE_DIR
#error "PDFRAC_MISUSE_DIR (the absolute path of unittest/lammps/misuse) must be defined"
#endif

namespace {

// PDTEST_MISUSE_DIR runs another folder's table (e.g. to try a new file outside the tree)
const std::string kMisuseDir = getenv("PDTEST_MISUSE_DIR") ? getenv("PDTEST_MISUSE_DIR")
                                                            : PDFRAC_MISUSE_DIR;

enum class Expect { ERROR, WARNING, OK };

const char *expect_name(Expect e)
{
  return e == Expect::ERROR ? "error" : e == Expect::WARNING ? "warning" : "ok";
}

struct Case {
  std::string file;    // base name, e.g. pair.cases
  int line;            // of its `case` line
  std::string name;
  Expect expect;
  std::string text;    // the substring of error / warning
  std::string commands;
};

struct Problem {
  std::string file;
  int line;
  std::string what;
};

struct Table {
  std::vector<std::string> files;
  std::vector<Case> cases;    // well-formed, unique names
  std::vector<Problem> problems;
};

std::string trim(const std::string &s)
{
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// first word, and the rest trimmed
void split_first(const std::string &s, std::string &word, std::string &rest)
{
  const size_t sp = s.find_first_of(" \t");
  word = s.substr(0, sp);
  rest = sp == std::string::npos ? "" : trim(s.substr(sp));
}

bool valid_name(const std::string &name)
{
  if (name.empty()) return false;
  for (char ch : name)
    if (!(std::isalnum((unsigned char) ch) || ch == '_')) return false;
  return true;
}

std::vector<std::string> case_files()
{
  std::vector<std::string> files;
  DIR *dir = opendir(kMisuseDir.c_str());
  if (!dir) return files;
  while (struct dirent *e = readdir(dir)) {
    const std::string n = e->d_name;
    if (n.size() > 6 && n.compare(n.size() - 6, 6, ".cases") == 0 && n[0] != '.')
      files.push_back(n);
  }
  closedir(dir);
  std::sort(files.begin(), files.end());
  return files;
}

// one file's cases into the table; a malformed case is reported and left out
void parse_file(const std::string &file, Table &t, std::map<std::string, std::string> &seen)
{
  std::ifstream in(kMisuseDir + "/" + file);
  if (!in) {
    t.problems.push_back({file, 0, "cannot be read"});
    return;
  }
  enum { OUTSIDE, NEED_EXPECT, BODY } state = OUTSIDE;
  Case c;
  bool bad = false;
  auto problem = [&](int line, const std::string &what) {
    t.problems.push_back({file, line, what});
  };
  auto finish = [&](int line) {
    if (!bad && trim(c.commands).empty()) {
      problem(line, "case " + c.name + " has no commands");
      bad = true;
    }
    if (!bad) {
      const auto it = seen.find(c.name);
      if (it != seen.end()) {
        problem(c.line, "duplicate case name " + c.name + " (first at " + it->second + ")");
      } else {
        seen[c.name] = file + ":" + std::to_string(c.line);
        t.cases.push_back(c);
      }
    }
    state = OUTSIDE;
  };
  auto start = [&](int line, const std::string &rest) {
    c = Case{file, line, rest, Expect::OK, "", ""};
    bad = false;
    if (!valid_name(rest)) {
      problem(line, "case name '" + rest + "' must be letters, digits and underscores");
      bad = true;
    }
    state = NEED_EXPECT;
  };

  std::string raw;
  int lineno = 0;
  while (std::getline(in, raw)) {
    lineno++;
    const std::string line = trim(raw);
    std::string word, rest;
    split_first(line, word, rest);
    if (state == OUTSIDE) {
      if (line.empty() || line[0] == '#') continue;
      if (word == "case")
        start(lineno, rest);
      else
        problem(lineno, "unknown directive '" + word + "' outside a case (expected 'case')");
      continue;
    }
    if (state == NEED_EXPECT) {
      if (line.empty() || line[0] == '#') continue;
      if (word == "expect") {
        std::string kind, text;
        split_first(rest, kind, text);
        if (kind == "error" || kind == "warning") {
          c.expect = kind == "error" ? Expect::ERROR : Expect::WARNING;
          c.text = text;
          if (text.empty()) {
            problem(lineno, "case " + c.name + ": 'expect " + kind + "' needs a substring");
            bad = true;
          }
        } else if (kind == "ok" && text.empty()) {
          c.expect = Expect::OK;
        } else {
          problem(lineno, "case " + c.name + ": unknown expectation '" + rest +
                              "' (expected 'error <text>', 'warning <text>' or 'ok')");
          bad = true;
        }
        state = BODY;
        continue;
      }
      problem(lineno, "case " + c.name + ": 'expect ...' must follow 'case', got '" + line + "'");
      bad = true;
      state = BODY;
    }
    // BODY: LAMMPS commands up to `end`
    if (line == "end") {
      finish(lineno);
    } else if (word == "case") {
      problem(c.line, "case " + c.name + " has no 'end' before the next case (line " +
                          std::to_string(lineno) + ")");
      bad = true;
      finish(lineno);
      start(lineno, rest);
    } else if (word == "expect") {
      problem(lineno, "case " + c.name + ": a second 'expect'");
      bad = true;
    } else {
      c.commands += raw + "\n";
    }
  }
  if (state != OUTSIDE) {
    problem(c.line, "case " + c.name + " has no 'end' (end of file)");
    bad = true;
    finish(lineno);
  }
}

const Table &table()
{
  static Table t;
  static bool loaded = false;
  if (!loaded) {
    loaded = true;
    t.files = case_files();
    std::map<std::string, std::string> seen;
    for (const auto &f : t.files) parse_file(f, t, seen);
  }
  return t;
}

bool contains(const std::string &s, const std::string &part)
{
  return s.find(part) != std::string::npos;
}

std::vector<std::string> read_lines(const std::string &path)
{
  std::vector<std::string> lines;
  std::ifstream in(path);
  std::string l;
  while (std::getline(in, l)) lines.push_back(l);
  return lines;
}

std::string tail(const std::vector<std::string> &lines, size_t n)
{
  std::string out;
  for (size_t k = lines.size() > n ? lines.size() - n : 0; k < lines.size(); k++)
    out += "    | " + lines[k] + "\n";
  return out;
}

// rank 0's pid, the same temporary names on every rank
long shared_pid()
{
  long pid = (long) getpid();
  MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  return pid;
}

class MisuseCase : public ::testing::Test {
 public:
  explicit MisuseCase(const Case &c) : c_(c) {}
  void TestBody() override;

 private:
  Case c_;
};

void MisuseCase::TestBody()
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const std::string stem = "/tmp/pdfrac_misuse_" + c_.name + "_" + std::to_string(shared_pid());
  const std::string input = stem + ".in", log = stem + ".log";
  if (rank == 0) std::ofstream(input) << c_.commands;
  MPI_Barrier(MPI_COMM_WORLD);

  const std::string where = c_.file + ":" + std::to_string(c_.line) + " case " + c_.name;
  std::string lammps_error, other_error, energy_error;
  double pe = NAN, ke = NAN;
  LAMMPS_NS::LAMMPS *lmp = pdtest::open_lammps_logged(log);
  try {
    lmp->input->one("variable base index " + kMisuseDir + "/base");
    lmp->input->file(input.c_str());
  } catch (LAMMPS_NS::LAMMPSException &e) {
    lammps_error = e.what();
    if (lammps_error.empty()) lammps_error = "(an ERROR with an empty message)";
  } catch (std::exception &e) {
    other_error = std::string("a non-LAMMPS exception: ") + e.what();
  } catch (...) {
    other_error = "an exception of unknown type";
  }
  const bool ran_through = lammps_error.empty() && other_error.empty();
  if (ran_through && c_.expect != Expect::ERROR) {
    try {
      pe = pdtest::evaluate(lmp, "pe");
      ke = pdtest::evaluate(lmp, "ke");
    } catch (LAMMPS_NS::LAMMPSException &e) {
      energy_error = e.what();
    }
  }
  pdtest::close_lammps(lmp);
  MPI_Barrier(MPI_COMM_WORLD);
  const std::vector<std::string> lines = read_lines(log);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0 && !getenv("PDTEST_KEEP_LOGS")) {
    std::remove(input.c_str());
    std::remove(log.c_str());
  }
  const std::string context = where + "\n  log tail:\n" + tail(lines, 12);

  ASSERT_TRUE(other_error.empty()) << where << ": " << other_error << "\n" << context;
  if (c_.expect == Expect::ERROR) {
    ASSERT_FALSE(ran_through) << where << ": expected an ERROR containing '" << c_.text
                              << "', but the commands ran through\n"
                              << context;
    EXPECT_TRUE(contains(lammps_error, c_.text))
        << where << ": expected an ERROR containing '" << c_.text << "', got: " << lammps_error;
    return;
  }

  ASSERT_TRUE(ran_through) << where << ": expected to run through, got: " << lammps_error << "\n"
                           << context;
  ASSERT_TRUE(energy_error.empty())
      << where << ": pe and ke cannot be evaluated (does the case end with a run?): "
      << energy_error;
  EXPECT_TRUE(std::isfinite(pe)) << where << ": pe = " << pe;
  EXPECT_TRUE(std::isfinite(ke)) << where << ": ke = " << ke;
  std::vector<std::string> warnings;
  for (const auto &l : lines)
    if (l.compare(0, 8, "WARNING:") == 0) warnings.push_back(l);
  std::string all_warnings;
  for (const auto &w : warnings) all_warnings += "    " + w + "\n";
  if (c_.expect == Expect::WARNING) {
    bool found = false;
    for (const auto &w : warnings) found = found || contains(w, c_.text);
    EXPECT_TRUE(found) << where << ": no WARNING line contains '" << c_.text << "'; warnings:\n"
                       << (all_warnings.empty() ? "    (none)\n" : all_warnings) << context;
  } else {
    for (const auto &w : warnings)
      EXPECT_FALSE(contains(w, "pd/") || contains(w, "PD_") || contains(w, "PDFRAC"))
          << where << ": expect ok, but PDFRAC warned: " << w;
  }
}

// every well-formed case is a test; registered before main() runs the tests
bool register_cases()
{
  for (const auto &c : table().cases) {
    ::testing::RegisterTest("Misuse/Table", c.name.c_str(), nullptr, nullptr, __FILE__, __LINE__,
                            [c]() -> ::testing::Test * { return new MisuseCase(c); });
  }
  return true;
}

const bool registered = register_cases();

}    // namespace

TEST(Misuse, Summary)
{
  ASSERT_TRUE(registered);
  const Table &t = table();
  pdtest::report("misuse directory " + kMisuseDir);
  std::map<std::string, std::map<std::string, int>> counts;
  for (const auto &c : t.cases) counts[c.file][expect_name(c.expect)]++;
  int total[3] = {0, 0, 0};
  for (const auto &f : t.files) {
    auto &n = counts[f];
    pdtest::report(f + ": " +
                   std::to_string(n["error"] + n["warning"] + n["ok"]) + " cases (" +
                   std::to_string(n["error"]) + " error, " + std::to_string(n["warning"]) +
                   " warning, " + std::to_string(n["ok"]) + " ok)");
    total[0] += n["error"];
    total[1] += n["warning"];
    total[2] += n["ok"];
  }
  pdtest::report("all " + std::to_string(t.files.size()) + " files: " +
                 std::to_string(total[0] + total[1] + total[2]) + " cases (" +
                 std::to_string(total[0]) + " error, " + std::to_string(total[1]) + " warning, " +
                 std::to_string(total[2]) + " ok)");
  EXPECT_FALSE(t.files.empty()) << "no *.cases file in " << kMisuseDir;
  for (const auto &p : t.problems)
    ADD_FAILURE() << "malformed " << p.file << ":" << p.line << ": " << p.what;
}
