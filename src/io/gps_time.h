#pragma once
// Internal to the io module: GPS calendar arithmetic in integer nanoseconds.
// GPS time starts at 1980-01-06 00:00:00 (GPST); GPST = UTC + leap seconds
// (the table in gps_time.cpp, 18 s since 2017-01-01).
#include <cstdint>
#include <optional>

namespace tandem::io::detail {

inline constexpr std::int64_t kSecondsPerWeek = 604800;
inline constexpr std::int64_t kNanosecondsPerWeek = kSecondsPerWeek * 1000000000LL;

// ns + weeks * kNanosecondsPerWeek, or nullopt when that does not fit in
// 64 bits (a week number from a hostile file: beyond ~15000 weeks).
std::optional<std::int64_t> plusWeeks(std::int64_t ns, std::int64_t weeks);

// Days from 1970-01-01 to a proleptic Gregorian date (any year).
std::int64_t daysFromCivil(int year, int month, int day);

// Nanoseconds since the GPS epoch for a calendar date and time on the same
// scale (GPST in, GPST out; UTC in, "UTC since the GPS epoch" out).
// year in [kMinCalendarYear, kMaxCalendarYear] (beyond, 64-bit ns overflow).
inline constexpr int kMinCalendarYear = 1980;
inline constexpr int kMaxCalendarYear = 2200;
std::int64_t nanosecondsSinceGpsEpoch(int year, int month, int day, int hour, int minute,
                                      std::int64_t second_ns);

// GPS - UTC [s] at a UTC instant given as nanoseconds since the GPS epoch
// (0 before 1981-07-01).
int leapSecondsAtUtc(std::int64_t utc_ns_since_gps_epoch);

}  // namespace tandem::io::detail
