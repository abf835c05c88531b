#pragma once
// Downloads an Open-Meteo forecast for a site's position with libcurl. The
// base address is a parameter so that tests serve a recorded response from a
// local server; nothing here runs at build or test time against the internet.

#include <string>

namespace dzbrief {

struct ForecastRequest {
  double lat_deg = 0.0, lon_deg = 0.0;
  std::string time_zone = "UTC";  ///< IANA name: the response's hourly times are in it
  std::string model;              ///< Open-Meteo model name; empty: Open-Meteo's best match
  int days = 2;                   ///< 1-16
  std::string base_url = "https://api.open-meteo.com/v1/forecast";
  double timeout_s = 30.0;
  /// Appended to every failure: what the caller's user can do instead.
  std::string advice = " (no forecast was written)";
};

/// The default base address, or $DZBRIEF_OPEN_METEO_URL when it is set.
std::string defaultForecastUrl();

/// The request's full address: every level the canopy can fly through (10,
/// 80, 120 and 180 m, and 1000 to 700 hPa with their heights), gusts, speeds in knots.
std::string forecastUrl(const ForecastRequest& request);

/// Fetches the forecast and returns the response as Open-Meteo JSON with a
/// "dzbrief_request" member (model, address, fetch time) added. Throws
/// InputError on any failure: no network, an HTTP error (with Open-Meteo's
/// reason), or a body that is not a forecast; the message suggests --winds FILE.
std::string fetchForecast(const ForecastRequest& request);

}  // namespace dzbrief
