#include "core/time.h"

#include <date/date.h>
#include <date/tz.h>

#include <cstdlib>
#include <sstream>

#include "core/diagnostics.h"

namespace dzbrief {

namespace {
const date::time_zone* zoneOrNull(const std::string& zone) {
  try {
    return date::locate_zone(zone);
  } catch (const std::exception&) {
    return nullptr;
  }
}
}  // namespace

void checkTimeZone(const std::string& what, const std::string& zone) {
  if (!zoneOrNull(zone))
    throw InputError(what + ": \"" + zone + "\" is not an IANA time zone (e.g. America/Los_Angeles, Europe/Berlin, UTC)");
}

std::string formatInZone(UtcTime t, const std::string& zone, const char* format) {
  const date::time_zone* z = zoneOrNull(zone);
  if (!z) z = date::locate_zone("UTC");
  return date::format(format, date::make_zoned(z, t));
}

std::string dateInZone(UtcTime t, const std::string& zone) { return formatInZone(t, zone, "%Y-%m-%d"); }

std::optional<UtcDay> parseDate(const std::string& text) {
  if (text.size() != 10) return std::nullopt;
  std::istringstream in(text);
  date::year_month_day ymd{};
  in >> date::parse("%Y-%m-%d", ymd);
  if (in.fail() || in.peek() != std::char_traits<char>::eof() || !ymd.ok()) return std::nullopt;
  return date::sys_days(ymd);
}

std::optional<UtcTime> parseLocalDateTime(const std::string& text, const std::string& zone) {
  const date::time_zone* z = zoneOrNull(zone);
  if (!z) return std::nullopt;
  std::string t = text;
  if (t.size() == 16 && t[10] == ' ') t[10] = 'T';
  if (t.size() != 16 || t[10] != 'T') return std::nullopt;
  if (!parseDate(t.substr(0, 10))) return std::nullopt;
  std::istringstream in(t);
  date::local_seconds local;
  in >> date::parse("%Y-%m-%dT%H:%M", local);
  if (in.fail() || in.peek() != std::char_traits<char>::eof()) return std::nullopt;
  const auto info = z->get_info(local);
  if (info.result == date::local_info::nonexistent) return std::nullopt;
  // An ambiguous time (autumn fall-back) is taken as the first of the two.
  return UtcTime(local.time_since_epoch() - info.first.offset);
}

std::optional<UtcTime> resolveDayTime(int day, int hour, int minute, UtcTime reference) {
  if (day < 1 || day > 31 || hour < 0 || hour > 24 || minute < 0 || minute > 59) return std::nullopt;
  const date::year_month ref_month = date::year_month_day(date::floor<date::days>(reference)).year() /
                                     date::year_month_day(date::floor<date::days>(reference)).month();
  std::optional<UtcTime> best;
  for (int delta : {-1, 0, 1}) {
    const date::year_month ym = ref_month + date::months(delta);
    const date::year_month_day ymd = ym / date::day(static_cast<unsigned>(day));
    if (!ymd.ok()) continue;
    const UtcTime t = date::sys_days(ymd) + std::chrono::hours(hour) + std::chrono::minutes(minute);
    if (!best || std::abs((t - reference).count()) < std::abs((*best - reference).count())) best = t;
  }
  return best;
}

UtcTime nowUtc() { return std::chrono::time_point_cast<std::chrono::seconds>(std::chrono::system_clock::now()); }

}  // namespace dzbrief
