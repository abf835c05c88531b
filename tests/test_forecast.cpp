// The forecast download, against a local HTTP server that this test starts on
// 127.0.0.1 and that serves a recorded Open-Meteo response: nothing here
// reaches the internet.

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "test_util.h"

using dzbrief::testing::CommandResult;
using dzbrief::testing::readAll;
using dzbrief::testing::runDzbrief;
using dzbrief::testing::ScratchDir;
using dzbrief::testing::sourcePath;
namespace fs = std::filesystem;

namespace {

/// Answers every request with one status and body, on an ephemeral loopback
/// port, until destroyed; it stops by itself after 60 s.
class LocalHttpServer {
 public:
  LocalHttpServer(int status, std::string body) : status_(status), body_(std::move(body)) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    ::listen(fd_, 4);
    socklen_t len = sizeof addr;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~LocalHttpServer() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1/forecast"; }
  std::string lastRequest() {
    std::lock_guard<std::mutex> lock(mutex_);
    return request_;
  }

 private:
  void serve() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!stop_ && std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      const int c = ::accept(fd_, nullptr, nullptr);
      if (c < 0) continue;
      std::string request;
      char buf[4096];
      while (request.find("\r\n\r\n") == std::string::npos) {
        pollfd q{c, POLLIN, 0};
        if (::poll(&q, 1, 2000) <= 0) break;
        const ssize_t n = ::recv(c, buf, sizeof buf, 0);
        if (n <= 0) break;
        request.append(buf, static_cast<size_t>(n));
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        request_ = request.substr(0, request.find("\r\n"));
      }
      const std::string reply = "HTTP/1.1 " + std::to_string(status_) + " X\r\nContent-Type: application/json\r\n"
                                "Content-Length: " + std::to_string(body_.size()) + "\r\nConnection: close\r\n\r\n" + body_;
      for (size_t sent = 0; sent < reply.size();) {
        const ssize_t n = ::send(c, reply.data() + sent, reply.size() - sent, MSG_NOSIGNAL);
        if (n <= 0) break;
        sent += static_cast<size_t>(n);
      }
      ::close(c);
    }
  }

  int status_;
  std::string body_;
  int fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::string request_;
};

const std::string kElsinore = sourcePath("sites/elsinore.json");
const std::string kRecorded = sourcePath("tests/data/winds/open-meteo-full.json");

}  // namespace

TEST(Forecast, DownloadsForTheSiteAndSavesAReadableFile) {
  LocalHttpServer server(200, readAll(kRecorded));
  ScratchDir dir;
  CommandResult r = runDzbrief("forecast --site " + kElsinore + " --out " + dir.file("today.json") +
                               " --model gfs_seamless --forecast-url " + server.url());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string request = server.lastRequest();
  EXPECT_EQ(request.rfind("GET /v1/forecast?latitude=33.63", 0), 0u) << request;
  for (const char* part : {"longitude=-117.29", "wind_speed_925hPa", "geopotential_height_850hPa", "wind_gusts_10m",
                           "timezone=America%2FLos_Angeles", "models=gfs_seamless", "wind_speed_unit=kn"})
    EXPECT_NE(request.find(part), std::string::npos) << part << " in " << request;
  auto saved = nlohmann::json::parse(readAll(dir.file("today.json")));
  EXPECT_EQ(saved["dzbrief_request"]["model"], "gfs_seamless");
  EXPECT_EQ(saved["hourly"]["time"].size(), 48u);
  // The saved file is a --winds input whose sheets name the model.
  CommandResult plan = runDzbrief("plan --site " + kElsinore + " --out " + dir.file("plan") + " --iterations 1500 --winds " +
                                  dir.file("today.json") + " --from 2026-12-14T10:00 --to 2026-12-14T10:00");
  ASSERT_EQ(plan.status, 0) << plan.err;
  auto summary = nlohmann::json::parse(readAll(dir.file("plan/summary.json")));
  EXPECT_NE(summary["wind_source"]["source"].get<std::string>().find("Open-Meteo forecast (gfs_seamless)"),
            std::string::npos);
  EXPECT_EQ(summary["wind_source"]["valid_local"], "2026-12-14T10:00:00-0800");
}

TEST(Forecast, BriefFetchesTheForecastItself) {
  LocalHttpServer server(200, readAll(kRecorded));
  ScratchDir out;
  CommandResult r = runDzbrief("brief --site " + kElsinore + " --out " + out.path() + " --iterations 800 --forecast " +
                               "--forecast-url " + server.url() + " --from 2026-12-14T09:00 --to 2026-12-14T10:00");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out.file("open-meteo-2026-12-14-0900.png")));
  EXPECT_TRUE(fs::exists(out.file("open-meteo-2026-12-14-1000.png")));
  auto s = nlohmann::json::parse(readAll(out.file("summary.json")));
  EXPECT_EQ(s["conditions_verified"], 2);
  EXPECT_EQ(s["date"], "2026-12-14");  // the forecast's date, not today's
}

TEST(Forecast, FailuresAreClearAndWriteNothing) {
  ScratchDir dir;
  // A server that refuses the request, with Open-Meteo's reason.
  {
    LocalHttpServer server(400, R"({"error": true, "reason": "Cannot initialize WeatherVariable from invalid String value tornado"})");
    CommandResult r = runDzbrief("forecast --site " + kElsinore + " --out " + dir.file("f.json") + " --forecast-url " +
                                 server.url());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("answered HTTP 400: Cannot initialize WeatherVariable"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--winds FILE"), std::string::npos) << r.err;
  }
  // A server that sends something other than a forecast.
  {
    LocalHttpServer server(200, "<html>captive portal</html>");
    CommandResult r = runDzbrief("forecast --site " + kElsinore + " --out " + dir.file("f.json") + " --forecast-url " +
                                 server.url());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("did not send an Open-Meteo forecast"), std::string::npos) << r.err;
  }
  // No network: nothing listens on the port any more.
  std::string closed;
  {
    LocalHttpServer server(200, "{}");
    closed = server.url();
  }
  CommandResult r = runDzbrief("forecast --site " + kElsinore + " --out " + dir.file("f.json") + " --forecast-url " + closed);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot download the forecast"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--winds FILE"), std::string::npos) << r.err;
  CommandResult b = runDzbrief("brief --site " + kElsinore + " --out " + dir.file("sheets") + " --forecast --forecast-url " + closed);
  EXPECT_EQ(b.status, 2);
  EXPECT_TRUE(fs::is_empty(dir.path())) << "nothing written";
}
