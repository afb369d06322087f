#include <cstdio>

int main() {
  std::printf("furrow %s\n", FURROW_VERSION);
  return 0;
}
