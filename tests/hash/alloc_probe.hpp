// The largest single operator new request since the last reset, counted by the replacement
// operator new in test_png.cpp (for the whole cardan_tests_hash executable), to show that a
// reader allocates nothing huge for a small hostile file.
#pragma once

#include <atomic>
#include <cstddef>

extern std::atomic<std::size_t> g_largest_new;
