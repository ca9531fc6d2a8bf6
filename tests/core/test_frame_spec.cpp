#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "core/frame_spec.hpp"
#include "core/output_pattern.hpp"

using namespace deform;

TEST_CASE("frame specs expand ranges, steps, lists and negative frames") {
  CHECK(parse_frame_spec("1-5") == std::vector<int>{1, 2, 3, 4, 5});
  CHECK(parse_frame_spec("1001-1009x4") == std::vector<int>{1001, 1005, 1009});
  CHECK(parse_frame_spec("1,3,7-9") == std::vector<int>{1, 3, 7, 8, 9});
  CHECK(parse_frame_spec("-3--1") == std::vector<int>{-3, -2, -1});
  CHECK(parse_frame_spec("-2-1") == std::vector<int>{-2, -1, 0, 1});
  CHECK(parse_frame_spec("5,1-6x2,5") == std::vector<int>{5, 1, 3});
  CHECK(parse_frame_spec("7") == std::vector<int>{7});
}

TEST_CASE("bad frame specs are refused with the offending item") {
  for (const char* bad : {"", "1-", "a", "5-1", "1-10x0", "1-10x-2", "1,,2", "1-3y2", "1-10x", " 1"}) {
    INFO(bad);
    try {
      parse_frame_spec(bad);
      FAIL("accepted");
    } catch (const Error& e) {
      CHECK(e.exit_code() == kExitBadJob);
      CHECK(std::string(e.what()).find("frame spec") != std::string::npos);
    }
  }
}

TEST_CASE("output patterns pad frames for #, @ and printf tokens") {
  CHECK(expand_frame_pattern("out/a.####.obj", 7) == "out/a.0007.obj");
  CHECK(expand_frame_pattern("out/a.#.obj", 7) == "out/a.0007.obj");
  CHECK(expand_frame_pattern("a.@@@.exr", 42) == "a.042.exr");
  CHECK(expand_frame_pattern("a.@.exr", 42) == "a.42.exr");
  CHECK(expand_frame_pattern("a.%04d.exr", 12) == "a.0012.exr");
  CHECK(expand_frame_pattern("a.%d.exr", 12) == "a.12.exr");
  CHECK(expand_frame_pattern("a.####.obj", -5) == "a.-0005.obj");
  CHECK(expand_frame_pattern("a.####.obj", 123456) == "a.123456.obj");
  CHECK(expand_frame_pattern("still.obj", 3) == "still.obj");
  CHECK(expand_frame_pattern("100%%_%03d.exr", 3) == "100%_003.exr");
  CHECK(has_frame_token("a.#.obj"));
  CHECK_FALSE(has_frame_token("a.obj"));
  CHECK_THROWS_AS(expand_frame_pattern("a.##.%04d.obj", 1), Error);
  CHECK_THROWS_AS(expand_frame_pattern("a.%s.obj", 1), Error);
}

TEST_CASE("frames beyond the job's are refused from the spec's ranges, naming them, without expanding") {
  const long long lo = 1, hi = 10;
  CHECK_NOTHROW(check_frames_defined("1-10", lo, hi, "--frames"));
  CHECK_NOTHROW(check_frames_defined("2,4-6x2,10", lo, hi, "--frames"));
  try {
    check_frames_defined("1-100000000", lo, hi, "--frames");  // 1e8 frames: answered at once
    FAIL("accepted");
  } catch (const Error& e) {
    CHECK(e.exit_code() == kExitBadJob);
    CHECK(std::string(e.what()) ==
          "--frames: frame spec '1-100000000' names 99999990 frames the job does not define (11-100000000); "
          "the job's frames are 1-10");
  }
  try {
    check_frames_defined("-2-3,9-13x2,12", lo, hi, "job.json: /frames");
    FAIL("accepted");
  } catch (const Error& e) {
    CHECK(std::string(e.what()) ==
          "job.json: /frames: frame spec '-2-3,9-13x2,12' names 6 frames the job does not define (-2-0, 11-13x2, 12); "
          "the job's frames are 1-10");
  }
  CHECK_THROWS_AS(check_frames_defined("", lo, hi, "--frames"), Error);
  CHECK(format_frame_spec({1, 2, 3, 7, 9, 10}) == "1-3,7,9-10");
  CHECK(parse_frame_ranges("1-10x3").back().last == 10);
  CHECK(parse_frame_ranges("1-9x3").back().last == 7);
}
