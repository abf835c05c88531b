#pragma once
// Dates, times and time zones, through Howard Hinnant's date library (the
// IANA database of the operating system): no calendar code of our own.

#include <chrono>
#include <optional>
#include <string>

namespace dzbrief {

using UtcTime = std::chrono::time_point<std::chrono::system_clock, std::chrono::seconds>;
using UtcDay = std::chrono::time_point<std::chrono::system_clock, std::chrono::duration<int, std::ratio<86400>>>;

/// Throws InputError naming `what` when `zone` is not an IANA time zone.
void checkTimeZone(const std::string& what, const std::string& zone);

/// "2026-12-12 10:00 PST" (or another strftime-style format) in `zone`.
std::string formatInZone(UtcTime t, const std::string& zone, const char* format = "%Y-%m-%d %H:%M %Z");
/// The calendar date, YYYY-MM-DD, of `t` in `zone`.
std::string dateInZone(UtcTime t, const std::string& zone);

/// Parses YYYY-MM-DD; nullopt unless it is a real calendar date (no 2026-02-30).
std::optional<UtcDay> parseDate(const std::string& text);
/// Parses YYYY-MM-DDTHH:MM (or with a space) as a local time in `zone`.
/// Nullopt when it does not parse or the time does not exist there (a spring-forward gap).
std::optional<UtcTime> parseLocalDateTime(const std::string& text, const std::string& zone);

/// A report that gives only day of month, hour and minute (METAR and FB
/// "121853Z"): the UTC time with that day nearest to `reference`, in the
/// reference's month or the one before or after. Nullopt if no such day exists.
std::optional<UtcTime> resolveDayTime(int day, int hour, int minute, UtcTime reference);

UtcTime nowUtc();

}  // namespace dzbrief
