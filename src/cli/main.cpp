// The skinbot command: argument parsing and calls into the library, nothing else.
#include <cstdio>
int main(int, char**) {
  std::puts("skinbot: under construction");
  return 0;
}
