#include "weather/forecast_fetch.h"

#include <curl/curl.h>
#include <fmt/format.h>

#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/diagnostics.h"
#include "core/json_reader.h"
#include "core/time.h"

namespace dzbrief {

namespace {


size_t appendBody(char* data, size_t size, size_t count, void* body) {
  auto* s = static_cast<std::string*>(body);
  constexpr size_t kMaxBytes = 16u << 20;  // a 16-day forecast of every level is far smaller
  if (s->size() + size * count > kMaxBytes) return 0;  // makes curl fail with a write error
  s->append(data, size * count);
  return size * count;
}

std::string escape(CURL* curl, const std::string& s) {
  std::unique_ptr<char, decltype(&curl_free)> e(curl_easy_escape(curl, s.c_str(), static_cast<int>(s.size())), curl_free);
  return e ? std::string(e.get()) : s;
}

}  // namespace

std::string defaultForecastUrl() {
  const char* env = std::getenv("DZBRIEF_OPEN_METEO_URL");
  return env && *env ? env : ForecastRequest{}.base_url;
}

std::string forecastUrl(const ForecastRequest& r) {
  std::string hourly = "wind_speed_10m,wind_direction_10m,wind_gusts_10m";
  for (const char* h : {"80m", "120m", "180m"}) hourly += fmt::format(",wind_speed_{0},wind_direction_{0}", h);
  for (int p : {1000, 975, 950, 925, 900, 850, 800, 700})
    hourly += fmt::format(",wind_speed_{0}hPa,wind_direction_{0}hPa,geopotential_height_{0}hPa", p);
  std::unique_ptr<CURL, decltype(&curl_easy_cleanup)> curl(curl_easy_init(), curl_easy_cleanup);
  std::string url = fmt::format("{}?latitude={:.5f}&longitude={:.5f}&hourly={}&wind_speed_unit=kn&timezone={}&forecast_days={}",
                                r.base_url, r.lat_deg, r.lon_deg, hourly, curl ? escape(curl.get(), r.time_zone) : r.time_zone,
                                r.days);
  if (!r.model.empty()) url += "&models=" + (curl ? escape(curl.get(), r.model) : r.model);
  return url;
}

std::string fetchForecast(const ForecastRequest& r) {
  if (r.days < 1 || r.days > 16) throw InputError("forecast days must be from 1 to 16");
  static const CURLcode init = curl_global_init(CURL_GLOBAL_DEFAULT);
  if (init != CURLE_OK) throw InputError(std::string("libcurl could not start: ") + curl_easy_strerror(init) + r.advice);
  std::unique_ptr<CURL, decltype(&curl_easy_cleanup)> curl(curl_easy_init(), curl_easy_cleanup);
  if (!curl) throw InputError(std::string("libcurl could not start") + r.advice);
  const std::string url = forecastUrl(r);
  std::string body;
  char error[CURL_ERROR_SIZE] = "";
  curl_easy_setopt(curl.get(), CURLOPT_URL, url.c_str());
  curl_easy_setopt(curl.get(), CURLOPT_WRITEFUNCTION, appendBody);
  curl_easy_setopt(curl.get(), CURLOPT_WRITEDATA, &body);
  curl_easy_setopt(curl.get(), CURLOPT_ERRORBUFFER, error);
  curl_easy_setopt(curl.get(), CURLOPT_TIMEOUT_MS, static_cast<long>(r.timeout_s * 1000));
  curl_easy_setopt(curl.get(), CURLOPT_CONNECTTIMEOUT_MS, 10000L);
  curl_easy_setopt(curl.get(), CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(curl.get(), CURLOPT_USERAGENT, "dzbrief/" DZBRIEF_VERSION);
  const CURLcode rc = curl_easy_perform(curl.get());
  if (rc != CURLE_OK)
    throw InputError(fmt::format("cannot download the forecast from {}: {}{}", r.base_url,
                                 *error ? error : curl_easy_strerror(rc), r.advice));
  long status = 0;
  curl_easy_getinfo(curl.get(), CURLINFO_RESPONSE_CODE, &status);
  nlohmann::json doc = nlohmann::json::parse(body, nullptr, false);
  if (status != 200) {
    std::string reason = doc.is_object() && doc.value("reason", nlohmann::json()).is_string()
                             ? doc["reason"].get<std::string>()
                             : "no reason given";
    throw InputError(fmt::format("the forecast server {} answered HTTP {}: {}{}", r.base_url, status, reason, r.advice));
  }
  if (!doc.is_object() || !doc.contains("hourly"))
    throw InputError(fmt::format("the forecast server {} did not send an Open-Meteo forecast{}", r.base_url, r.advice));
  doc["dzbrief_request"] = {{"model", r.model.empty() ? "best match" : r.model},
                            {"url", url},
                            {"fetched_utc", formatInZone(nowUtc(), "UTC", "%Y-%m-%dT%H:%M:%SZ")}};
  return jsonFileText(doc, 1);
}

}  // namespace dzbrief
