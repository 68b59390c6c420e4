#include "gps_time.h"

#include "tandem/io/gnss_reader.h"

namespace tandem::io::detail {

std::optional<std::int64_t> plusWeeks(std::int64_t ns, std::int64_t weeks) {
  std::int64_t week_ns = 0;
  std::int64_t sum = 0;
  if (__builtin_mul_overflow(weeks, kNanosecondsPerWeek, &week_ns) ||
      __builtin_add_overflow(ns, week_ns, &sum)) {
    return std::nullopt;
  }
  return sum;
}

std::int64_t daysFromCivil(int year, int month, int day) {
  // H. Hinnant, "chrono-Compatible Low-Level Date Algorithms", days_from_civil.
  const std::int64_t y = static_cast<std::int64_t>(year) - (month <= 2 ? 1 : 0);
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t mp = (month + 9) % 12;  // March = 0
  const std::int64_t doy = (153 * mp + 2) / 5 + day - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

namespace {

const std::int64_t kGpsEpochDays = daysFromCivil(1980, 1, 6);

struct LeapStep {
  int year, month, day;  // UTC date from which GPS - UTC = seconds
  int seconds;
};

// GPS - UTC steps (IERS Bulletin C; the same table as RTKLIB's leaps[]).
constexpr LeapStep kLeapSteps[] = {
    {1981, 7, 1, 1},  {1982, 7, 1, 2},  {1983, 7, 1, 3},  {1985, 7, 1, 4},  {1988, 1, 1, 5},
    {1990, 1, 1, 6},  {1991, 1, 1, 7},  {1992, 7, 1, 8},  {1993, 7, 1, 9},  {1994, 7, 1, 10},
    {1996, 1, 1, 11}, {1997, 7, 1, 12}, {1999, 1, 1, 13}, {2006, 1, 1, 14}, {2009, 1, 1, 15},
    {2012, 7, 1, 16}, {2015, 7, 1, 17}, {2017, 1, 1, 18},
};

}  // namespace

std::int64_t nanosecondsSinceGpsEpoch(int year, int month, int day, int hour, int minute,
                                      std::int64_t second_ns) {
  const std::int64_t days = daysFromCivil(year, month, day) - kGpsEpochDays;
  const std::int64_t seconds = days * 86400 + hour * 3600 + minute * 60;
  return seconds * 1000000000LL + second_ns;
}

int leapSecondsAtUtc(std::int64_t utc_ns_since_gps_epoch) {
  int leap = 0;
  for (const LeapStep& step : kLeapSteps) {
    if (utc_ns_since_gps_epoch >= nanosecondsSinceGpsEpoch(step.year, step.month, step.day, 0, 0, 0)) {
      leap = step.seconds;
    }
  }
  return leap;
}

}  // namespace tandem::io::detail

namespace tandem::io {

double gpsSecondsOfWeek(int year, int month, int day, int hour, int minute, double second) {
  const std::int64_t days = detail::daysFromCivil(year, month, day) - detail::kGpsEpochDays;
  std::int64_t day_of_week = days % 7;
  if (day_of_week < 0) day_of_week += 7;
  return static_cast<double>(day_of_week * 86400 + hour * 3600 + minute * 60) + second;
}

int gpsWeek(int year, int month, int day) {
  const std::int64_t days = detail::daysFromCivil(year, month, day) - detail::kGpsEpochDays;
  const std::int64_t week = days >= 0 ? days / 7 : (days - 6) / 7;
  return static_cast<int>(week);
}

}  // namespace tandem::io
