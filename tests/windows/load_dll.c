/* Loads a DLL the way an engine does (LoadLibraryEx, the DLL's own folder searched for its
 * dependencies) and, for steadyhand's core DLL, calls sh_get_version_string: the Wine half of
 * the artifact check (tests/package/check_artifacts.py, tools/package.sh).
 *   sh_load_dll.exe PATH.dll [--version]
 * Prints what it did; exit 0 on success, 1 if the DLL or the function cannot be loaded. */
#include <stdio.h>
#include <string.h>
#include <windows.h>

typedef const char*(__cdecl* version_fn)(void);

int main(int argc, char** argv) {
  HMODULE dll;
  if (argc < 2) {
    fprintf(stderr, "usage: sh_load_dll PATH.dll [--version]\n");
    return 2;
  }
  dll = LoadLibraryExA(argv[1], NULL, LOAD_WITH_ALTERED_SEARCH_PATH);
  if (!dll) {
    printf("LoadLibraryEx %s failed: error %lu\n", argv[1], (unsigned long)GetLastError());
    return 1;
  }
  if (argc > 2 && strcmp(argv[2], "--version") == 0) {
    version_fn f = (version_fn)(void (*)(void))GetProcAddress(dll, "sh_get_version_string");
    if (!f) {
      printf("%s has no sh_get_version_string\n", argv[1]);
      return 1;
    }
    printf("loaded %s: steadyhand %s\n", argv[1], f());
  } else {
    printf("loaded %s\n", argv[1]);
  }
  FreeLibrary(dll);
  return 0;
}
