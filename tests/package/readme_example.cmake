# The README's example is examples/consumer/main.cpp exactly (a ```cpp block holding the whole
# file): run by ctest as `cmake -DSOURCE_DIR=... -P readme_example.cmake`.
file(READ ${SOURCE_DIR}/README.md readme)
file(READ ${SOURCE_DIR}/examples/consumer/main.cpp example)
string(FIND "${readme}" "```cpp\n${example}```\n" at)
if(at EQUAL -1)
  message(FATAL_ERROR "README.md does not show examples/consumer/main.cpp as it is: copy the file into its ```cpp block")
endif()
