#include "render/video.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

extern char** environ;

namespace furrow {
namespace {

bool IsExecutableFile(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(path.c_str(), X_OK) == 0;
}

// The last few lines of ffmpeg's log, to put into an error message.
std::string LogTail(const std::string& log_path) {
  std::ifstream in(log_path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  std::string tail;
  for (size_t i = lines.size() > 3 ? lines.size() - 3 : 0; i < lines.size(); ++i) {
    tail += (tail.empty() ? "" : " | ") + lines[i];
  }
  return tail.empty() ? "(no output)" : tail;
}

// Runs ffmpeg with `args`; its stdin is a new pipe when stdin_fd is given, stdout and stderr go
// to log_path. Returns the pid, or -1 with *error set.
pid_t Spawn(const std::vector<std::string>& args, const std::string& log_path, int* stdin_fd,
            std::string* error) {
  int pipe_fds[2] = {-1, -1};
  if (stdin_fd && pipe(pipe_fds) != 0) {
    *error = std::string("pipe: ") + std::strerror(errno);
    return -1;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (stdin_fd) {
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], 0);
    posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
    posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  } else {
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  }
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (stdin_fd) close(pipe_fds[0]);
  if (rc != 0) {
    if (stdin_fd) close(pipe_fds[1]);
    *error = "cannot start " + args[0] + ": " + std::strerror(rc);
    return -1;
  }
  if (stdin_fd) {
    fcntl(pipe_fds[1], F_SETFD, FD_CLOEXEC);
    *stdin_fd = pipe_fds[1];
  }
  return pid;
}

std::string Wait(pid_t pid, const std::string& log_path, const std::string& what) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return what + ": waitpid failed: " + std::strerror(errno);
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    unlink(log_path.c_str());  // a log of a good run says nothing
    return "";
  }
  return what + ": ffmpeg failed (" + LogTail(log_path) + "; log: " + log_path + ")";
}

// The video's folder must exist: ffmpeg would fail with a less helpful message.
std::string CheckFolder(const std::string& path) {
  const size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  struct stat st;
  if (!dir.empty() && (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))) {
    return "video " + path + ": the folder " + dir + " does not exist";
  }
  return "";
}

std::vector<std::string> EncoderArgs(const VideoOptions& o, const std::string& path) {
  // pad: x264 with yuv420p needs even sizes; a 1-pixel black edge is added to odd ones.
  return {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", o.preset,
          "-crf", std::to_string(o.crf), "-pix_fmt", "yuv420p", "-movflags", "+faststart", path};
}

}  // namespace

bool IsFfmpegAvailable(const std::string& program) {
  if (program.empty()) return false;
  if (program.find('/') != std::string::npos) return IsExecutableFile(program);
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && IsExecutableFile(dir + "/" + program)) return true;
  }
  return false;
}

std::string FfmpegMissingMessage(const std::string& program) {
  return "no video: '" + program +
         "' was not found (apt-get install ffmpeg); the PNG frames are kept";
}

std::string FramePath(const std::string& dir, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "%05d.png", index);
  return dir.empty() ? std::string(name) : dir + "/" + name;
}

VideoEncoder::~VideoEncoder() {
  if (is_open()) Close();
}

std::string VideoEncoder::Open(const std::string& path, int width, int height,
                               const VideoOptions& options) {
  if (is_open()) return "video " + path_ + " is already open";
  if (width <= 0 || height <= 0) return "video " + path + ": frame size must be > 0";
  if (options.fps <= 0) return "video " + path + ": fps must be > 0";
  if (!IsFfmpegAvailable(options.ffmpeg)) return FfmpegMissingMessage(options.ffmpeg);
  if (std::string e = CheckFolder(path); !e.empty()) return e;
  std::vector<std::string> args = {options.ffmpeg, "-y", "-hide_banner", "-loglevel", "error",
                                   "-f", "rawvideo", "-pix_fmt", "rgba", "-s",
                                   std::to_string(width) + "x" + std::to_string(height),
                                   "-framerate", std::to_string(options.fps), "-i", "-"};
  for (std::string& a : EncoderArgs(options, path)) args.push_back(std::move(a));
  log_path_ = path + ".ffmpeg.log";
  std::string error;
  pid_ = Spawn(args, log_path_, &fd_, &error);
  if (pid_ < 0) return "video " + path + ": " + error;
  path_ = path;
  width_ = width;
  height_ = height;
  frames_ = 0;
  return "";
}

std::string VideoEncoder::Write(const Image& frame) {
  if (!is_open()) return "video: not open";
  if (frame.width != width_ || frame.height != height_ ||
      frame.rgba.size() != static_cast<size_t>(width_) * height_ * 4) {
    return "video " + path_ + ": frame is " + std::to_string(frame.width) + "x" +
           std::to_string(frame.height) + ", the video " + std::to_string(width_) + "x" +
           std::to_string(height_);
  }
  // A dead ffmpeg must give an error, not kill us with SIGPIPE: block it around the write and
  // drop a pending one before unblocking.
  sigset_t pipe_set, old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  const uint8_t* p = frame.rgba.data();
  size_t left = frame.rgba.size();
  int err = 0;
  while (left > 0) {
    const ssize_t n = write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (err == EPIPE) {
    const timespec zero = {0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  if (err != 0) {
    const std::string path = path_;
    std::string close_error = Close();
    return "video " + path + ": writing to ffmpeg failed (" + std::strerror(err) + ")" +
           (close_error.empty() ? "" : "; " + close_error);
  }
  ++frames_;
  return "";
}

std::string VideoEncoder::Close() {
  if (!is_open()) return "";
  close(fd_);
  fd_ = -1;
  const pid_t pid = pid_;
  pid_ = -1;
  return Wait(pid, log_path_, "video " + path_);
}

std::string EncodePngSequence(const std::string& dir, const std::string& path,
                              const VideoOptions& options) {
  if (!IsFfmpegAvailable(options.ffmpeg)) return FfmpegMissingMessage(options.ffmpeg);
  if (std::string e = CheckFolder(path); !e.empty()) return e;
  if (access(FramePath(dir, 1).c_str(), R_OK) != 0) {
    return "video " + path + ": no frames (" + FramePath(dir, 1) + " is missing)";
  }
  std::vector<std::string> args = {options.ffmpeg, "-y", "-hide_banner", "-loglevel", "error",
                                   "-framerate", std::to_string(options.fps), "-i",
                                   (dir.empty() ? std::string("") : dir + "/") + "%05d.png"};
  for (std::string& a : EncoderArgs(options, path)) args.push_back(std::move(a));
  const std::string log_path = path + ".ffmpeg.log";
  std::string error;
  const pid_t pid = Spawn(args, log_path, nullptr, &error);
  if (pid < 0) return "video " + path + ": " + error;
  return Wait(pid, log_path, "video " + path);
}

}  // namespace furrow
