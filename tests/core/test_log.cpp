#include <catch2/catch.hpp>

#include <thread>

#include "core/log.hpp"

using namespace deform;

TEST_CASE("a heartbeat prints progress lines while a long step runs, none when quiet or short") {
  {
    Heartbeat hb("test step", std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    CHECK(hb.lines() >= 2);
  }
  {
    Heartbeat hb("short step", std::chrono::seconds(60));
    CHECK(hb.lines() == 0);  // ends before its first line: nothing printed, destructor returns at once
  }
  set_verbosity(Verbosity::kQuiet);
  {
    Heartbeat hb("quiet step", std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    CHECK(hb.lines() == 0);
  }
  set_verbosity(Verbosity::kNormal);
}
