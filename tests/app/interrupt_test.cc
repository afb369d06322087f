#include "app/interrupt.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

namespace furrow {
namespace {

volatile sig_atomic_t g_previous_handler_calls = 0;
void PreviousHandler(int) { g_previous_handler_calls = g_previous_handler_calls + 1; }

class InterruptTest : public ::testing::Test {
 protected:
  // A handler of our own stands for whatever was installed before the run.
  void SetUp() override {
    struct sigaction action {};
    action.sa_handler = PreviousHandler;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &saved_int_);
    sigaction(SIGTERM, &action, &saved_term_);
    g_previous_handler_calls = 0;
  }
  void TearDown() override {
    sigaction(SIGINT, &saved_int_, nullptr);
    sigaction(SIGTERM, &saved_term_, nullptr);
    ClearInterrupt();
  }
  struct sigaction saved_int_ {};
  struct sigaction saved_term_ {};
};

TEST_F(InterruptTest, SigintSetsTheFlag) {
  InterruptGuard guard;
  EXPECT_FALSE(InterruptRequested());
  raise(SIGINT);
  EXPECT_TRUE(InterruptRequested());
  EXPECT_EQ(InterruptSignal(), SIGINT);
  EXPECT_EQ(g_previous_handler_calls, 0) << "the guard's handler, not the old one, ran";
}

TEST_F(InterruptTest, SigtermSetsTheFlag) {
  InterruptGuard guard;
  raise(SIGTERM);
  EXPECT_TRUE(InterruptRequested());
  EXPECT_EQ(InterruptSignal(), SIGTERM);
}

// A closed terminal stops a run as SIGTERM does (issue 8, item 16).
TEST_F(InterruptTest, SighupSetsTheFlag) {
  struct sigaction saved {};
  sigaction(SIGHUP, nullptr, &saved);
  {
    InterruptGuard guard;
    raise(SIGHUP);
    EXPECT_TRUE(InterruptRequested());
    EXPECT_EQ(InterruptSignal(), SIGHUP);
  }
  struct sigaction after {};
  sigaction(SIGHUP, nullptr, &after);
  EXPECT_EQ(after.sa_handler, saved.sa_handler) << "the guard restores SIGHUP's handler";
}

TEST_F(InterruptTest, GuardRestoresThePreviousHandlers) {
  { InterruptGuard guard; }
  raise(SIGINT);
  raise(SIGTERM);
  EXPECT_EQ(g_previous_handler_calls, 2);
  EXPECT_FALSE(InterruptRequested());
}

TEST_F(InterruptTest, NewGuardClearsAnOldRequest) {
  RequestInterrupt();
  EXPECT_TRUE(InterruptRequested());
  InterruptGuard guard;
  EXPECT_FALSE(InterruptRequested());
}

TEST_F(InterruptTest, SecondSignalTerminatesTheProcess) {
  pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    InterruptGuard guard;
    raise(SIGINT);
    if (!InterruptRequested()) _exit(10);
    raise(SIGINT);  // the user insists: default action
    _exit(11);      // not reached
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
}

}  // namespace
}  // namespace furrow
