// Fixture: a library file that starts programs on lines 5-6 and 10-15; the
// check reports each. Comments (posix_spawn(), fork(), system()), threads and
// names that merely end in "system" (lines 16-18) are not reported.
#include <cstdlib>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>

void run(char** argv, char** env) {
  pid_t pid; posix_spawn(&pid, argv[0], nullptr, nullptr, argv, env);
  if (fork() == 0) execvp(argv[0], argv);
  std::system("polygen generate");
  FILE* p = popen("polyshear", "r");
  int status; waitpid(pid, &status, 0);
  vfork ();
  std::thread t([] {}); t.join();
  coordinate_system(0); file_system_size(1);
  /* a block comment's fork() */ int forks = 0;
}
