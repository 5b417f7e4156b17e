#pragma once
// How much slower this build runs than the Release build: a sanitizer build (AddressSanitizer, ThreadSanitizer)
// runs 5-13 times slower (docs/bad_input.md), so the limits that guard against a stalled plugin scale with it,
// and a test's real-time figure (late ALTER answers) is not asserted there. 1 in every other build.
namespace humanpt {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HUMANPT_SANITIZER_BUILD 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define HUMANPT_SANITIZER_BUILD 1
#endif
#endif

#ifdef HUMANPT_SANITIZER_BUILD
inline constexpr bool kSanitizerBuild = true;
inline constexpr double kBuildSlowdown = 10.0;
#else
inline constexpr bool kSanitizerBuild = false;
inline constexpr double kBuildSlowdown = 1.0;
#endif

}  // namespace humanpt
