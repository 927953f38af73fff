#include <catch2/catch.hpp>

#include <cerrno>
#include <csignal>

#include "cgpip/process/child_process.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;

TEST_CASE("run_child returns a program's exit code and both of its outputs apart") {
  test::TempDir tmp("child");
  const ChildResult r = run_child({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"}, tmp.path());
  CHECK(r.status == 3);
  CHECK_FALSE(r.timed_out);
  CHECK(r.out == "out\n");
  CHECK(r.err == "err\n");
}

TEST_CASE("run_child kills a program that outlives its timeout") {
  test::TempDir tmp("child");
  const ChildResult r = run_child({"/bin/sleep", "30"}, tmp.path(), 0.2);
  CHECK(r.timed_out);
  CHECK(r.status == -SIGKILL);
}

TEST_CASE("a child process is signalled, waited for, and never outlives its ChildProcess") {
  test::TempDir tmp("child");
  ChildProcess sleeper({"/bin/sleep", "30"}, tmp.path() / "a.out", tmp.path() / "a.err");
  CHECK(sleeper.running());
  CHECK_FALSE(sleeper.wait_for(0.05));
  CHECK(sleeper.stop(SIGTERM) == -SIGTERM);
  CHECK_FALSE(sleeper.running());

  pid_t pid = 0;
  {
    ChildProcess left({"/bin/sleep", "30"}, tmp.path() / "b.out", tmp.path() / "b.err");
    pid = left.pid();
    REQUIRE(left.running());
  }
  CHECK(::kill(pid, 0) == -1);  // killed and reaped: the pid names no process of ours any more
  CHECK(errno == ESRCH);
}
