// Tests of include/certgrasp/io/wrench_file.hpp: exact parsing (comments, blank lines, decimals
// and p/q rationals, the 7-column --dump-wrenches form), errors with 1-based line numbers, and
// the write_wrenches -> parse_wrenches round trip.

#include "certgrasp/io/wrench_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "certgrasp/errors.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;

Exact rat(long p, long q) {
  Exact r{mpz_class(p), mpz_class(q)};
  r.canonicalize();
  return r;
}

WrenchSet<Exact> parse(const std::string& text, const std::string& name = "test.txt") {
  std::istringstream in(text);
  return parse_wrenches(in, name);
}

/// The FileError thrown when parsing `text`; fails the test when none is thrown.
FileError parse_error(const std::string& text) {
  try {
    parse(text, "bad.txt");
  } catch (const FileError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return FileError("?", -1, "wrong type");
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return FileError("?", -1, "none");
}

using WrenchFileDir = test_support::TempDirTest;

TEST(WrenchFile, ParsesCommentsBlankLinesAndRationalsExactly) {
  const std::string text =
      "# a header comment\n"
      "\n"
      "1 0 0 0 0 0\n"
      "   \t  \n"
      "0.3 -1/3 2.5e-3 +7 -0 1e2   # trailing comment\n"
      "#1 2 3 4 5 6 (commented out)\n"
      "\t1/2\t0.1\t3\t4\t5\t6\n";
  const WrenchSet<Exact> w = parse(text);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w.wrenches[0], (Wrench<Exact>{1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(w.wrenches[1], (Wrench<Exact>{rat(3, 10), rat(-1, 3), rat(1, 400), 7, 0, 100}));
  EXPECT_EQ(w.wrenches[2], (Wrench<Exact>{rat(1, 2), rat(1, 10), 3, 4, 5, 6}));
  EXPECT_NE(w.wrenches[1][0], Exact(0.3));  // the decimal, not the double
  // Six-column lines all belong to contact 0.
  for (int c : w.contact_of) EXPECT_EQ(c, 0);
  EXPECT_EQ(w.num_contacts, 1);
}

TEST(WrenchFile, AcceptsCrlfAndMissingFinalNewline) {
  const WrenchSet<Exact> w = parse("1 2 3 4 5 6\r\n-1 -2 -3 -4 -5 -6");
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w.wrenches[0][5], 6);
  EXPECT_EQ(w.wrenches[1][5], -6);
}

TEST(WrenchFile, SevenColumnFormCarriesContactIndex) {
  const WrenchSet<Exact> w = parse(
      "0 1 0 0 0 0 0\n"
      "0 -1 0 0 0 0 0\n"
      "2 0 1/2 0 0 0 0\n"
      "1 0 0 1 0 0 0\n");
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w.contact_of, (std::vector<int>{0, 0, 2, 1}));
  EXPECT_EQ(w.num_contacts, 3);
  EXPECT_EQ(w.wrenches[2], (Wrench<Exact>{0, rat(1, 2), 0, 0, 0, 0}));
}

TEST(WrenchFile, WrongColumnCountReportsLine) {
  for (const std::string& bad : {std::string("1 2 3 4 5"), std::string("1 2 3 4 5 6 7 8"), std::string("1")}) {
    const FileError e = parse_error("# comment\n1 2 3 4 5 6\n" + bad + "\n1 2 3 4 5 6\n");
    EXPECT_EQ(e.line(), 3) << bad;
    EXPECT_EQ(e.path(), "bad.txt");
    EXPECT_NE(std::string(e.what()).find("bad.txt:3:"), std::string::npos) << e.what();
  }
}

TEST(WrenchFile, MalformedNumbersReportLine) {
  for (const std::string& bad : {"nan", "NaN", "inf", "-inf", "1e", "abc", "1.2.3", "1/0", "--1", "0x1", "1,5"}) {
    const FileError e = parse_error("1 2 3 4 5 6\n\n1 2 " + bad + " 4 5 6\n");
    EXPECT_EQ(e.line(), 3) << bad;
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

TEST(WrenchFile, BadContactIndexInSevenColumnForm) {
  for (const std::string& bad : {"-1", "1/2", "0.5", "x"}) {
    const FileError e = parse_error(bad + " 1 2 3 4 5 6\n");
    EXPECT_EQ(e.line(), 1) << bad;
  }
}

TEST(WrenchFile, EmptyFileIsAnError) {
  for (const std::string& text : {std::string(""), std::string("\n\n"), std::string("# only a comment\n  # another\n")}) {
    const FileError e = parse_error(text);
    EXPECT_EQ(e.line(), 0);
  }
}

TEST_F(WrenchFileDir, ReadsFromDisk) {
  const std::string path = write("w.txt", "# cross polytope half\n1 0 0 0 0 0\n0 1/3 0 0 0 0\n");
  const WrenchSet<Exact> w = read_wrench_file(path);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w.wrenches[1][1], rat(1, 3));
}

TEST_F(WrenchFileDir, MissingFileIsAFileError) {
  const std::string path = (dir_ / "does-not-exist.txt").string();
  try {
    read_wrench_file(path);
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

TEST_F(WrenchFileDir, ErrorsNameTheFileAndLine) {
  const std::string path = write("bad.txt", "1 2 3 4 5 6\n1 2 3 4 5 nan\n");
  try {
    read_wrench_file(path);
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find(path + ":2:"), std::string::npos) << e.what();
  }
}

TEST(WrenchFile, WriteThenParseRoundTripsExactly) {
  std::mt19937_64 rng(8675309);
  WrenchSet<Exact> w;
  for (int k = 0; k < 200; ++k) {
    Wrench<Exact> x;
    for (auto& v : x) {
      mpz_class num(static_cast<long>(rng() % 2000001) - 1000000);
      mpz_class den(static_cast<long>(rng() % 1000) + 1);
      if (rng() % 5 == 0) num *= mpz_class("340282366920938463463374607431768211457");  // big
      Exact q(num, den);
      q.canonicalize();
      v = q;
    }
    w.add(x, static_cast<int>(rng() % 5));
  }
  std::ostringstream out;
  write_wrenches(out, w);
  // One line per wrench, seven fields each.
  std::istringstream lines(out.str());
  int count = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    std::istringstream f(line);
    int fields = 0;
    for (std::string t; f >> t;) ++fields;
    ASSERT_EQ(fields, 7) << line;
  }
  EXPECT_EQ(count, 200);
  const WrenchSet<Exact> back = parse(out.str());
  EXPECT_EQ(back.wrenches, w.wrenches);
  EXPECT_EQ(back.contact_of, w.contact_of);
  EXPECT_EQ(back.num_contacts, w.num_contacts);
}

TEST(WrenchFile, WriterPrintsIntegersWithoutDenominator) {
  WrenchSet<Exact> w;
  w.add({1, rat(-3, 2), 0, rat(4, 2), -7, rat(1, 3)}, 3);
  std::ostringstream out;
  write_wrenches(out, w);
  EXPECT_EQ(out.str(), "3 1 -3/2 0 2 -7 1/3\n");
}

}  // namespace
}  // namespace certgrasp
