// `quadgrasp serve` against hostile and careless clients: bodies over the limit
// (announced, chunked, compressed, announced and never sent), hostile JSON (deep
// nesting, NaN, wrong types, bad base64), wrong content types and methods, a client that
// trickles bytes, idle keep-alive clients, and the API key. Each answer is a 4xx
// problem, the server stays up and answers others meanwhile.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <future>
#include <thread>

#include <gtest/gtest.h>

#include "api/base64.h"
#include "core/common/sanitizers.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/server_process.h"
#include "tests/support/test_meshes.h"
#include "tests/support/tiny_mesh_files.h"

namespace quadgrasp {
namespace {

using api::Json;
using testing::json_of;
using testing::seconds_since;
using testing::ServerProcess;
using Clock = std::chrono::steady_clock;

constexpr size_t kLimit = 2 << 20;  // --max-body-bytes of these tests
// ThreadSanitizer runs the server several times slower: timing bounds get twice the room
// there (a health check's 1 s is still short of the 2 s a stalled server would take).
constexpr double kSlack = kSanitizerBuild ? 2.0 : 1.0;

// A plain TCP connection, to send what httplib's client would not.
class RawConnection {
 public:
  explicit RawConnection(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(uint16_t(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) ADD_FAILURE() << "connect";
  }
  ~RawConnection() { ::close(fd_); }
  bool send(const std::string& bytes) {
    return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) == ssize_t(bytes.size());
  }
  // Everything until the peer closes or `seconds` pass.
  std::string receive_all(double seconds) { return receive_until({}, seconds); }
  // What arrives until it holds `marker` (empty: never), the peer closes, or `seconds` pass.
  std::string receive_until(const std::string& marker, double seconds) {
    std::string out;
    const auto until = Clock::now() + std::chrono::duration<double>(seconds);
    while (marker.empty() || out.find(marker) == std::string::npos) {
      const int left = int(std::chrono::duration<double, std::milli>(until - Clock::now()).count());
      pollfd p{fd_, POLLIN, 0};
      if (left <= 0 || ::poll(&p, 1, left) <= 0) break;
      char buf[65536];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        closed_ = true;
        break;
      }
      out.append(buf, size_t(n));
    }
    return out;
  }
  bool closed() const { return closed_; }

 private:
  int fd_ = -1;
  bool closed_ = false;
};

int status_of(const std::string& response) {
  return response.rfind("HTTP/1.1 ", 0) == 0 ? std::stoi(response.substr(9, 3)) : -1;
}

std::string body_of(const std::string& response) {
  const size_t at = response.find("\r\n\r\n");
  return at == std::string::npos ? "" : response.substr(at + 4);
}

class ServerLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<ServerProcess>(std::vector<std::string>{
        "--max-body-bytes", std::to_string(kLimit), "--receive-timeout", "2", "--io-timeout", "1",
        "--max-inflight-body-bytes", std::to_string(8 * kLimit)});
    client_ = server_->client();
  }
  void expect_alive() {
    auto health = client_->Get("/healthz");
    ASSERT_TRUE(health);
    EXPECT_EQ(health->status, 200);
    EXPECT_TRUE(server_->running());
  }
  httplib::Result post_json_text(const std::string& path, const std::string& text) {
    return client_->Post(path.c_str(), text, "application/json");
  }
  void expect_problem(const httplib::Result& r, int status, const std::string& detail_part,
                      const std::string& what) {
    ASSERT_TRUE(r) << what << ": " << httplib::to_string(r.error());
    EXPECT_EQ(r->status, status) << what << ": " << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json") << what;
    const Json p = Json::parse(r->body, nullptr, false);
    ASSERT_FALSE(p.is_discarded()) << what;
    EXPECT_EQ(p["status"], status) << what;
    EXPECT_NE(p["detail"].get<std::string>().find(detail_part), std::string::npos)
        << what << ": " << p["detail"];
    EXPECT_EQ(p["request_id"], r->get_header_value("X-Request-Id")) << what;
  }
  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(ServerLimits, ABodyOverTheLimitIsRefusedByContentLengthBeforeItIsRead) {
  const std::string big(kLimit + 1, 'x');
  const auto t = Clock::now();
  auto r = client_->Post("/v1/segment", big, "model/stl");
  expect_problem(r, 413, "--max-body-bytes", "Content-Length over the limit");
  EXPECT_EQ(r->get_header_value("Connection"), "close");
  EXPECT_LT(seconds_since(t), 2.0);
  // Exactly at the limit is read (and then judged as a mesh).
  auto at_limit = client_->Post("/v1/segment", std::string(kLimit, 'x'), "model/stl");
  ASSERT_TRUE(at_limit);
  EXPECT_EQ(at_limit->status, 422) << at_limit->body;
  expect_alive();
}

std::string chunked_head(const std::string& path, const std::string& type) {
  return "POST " + path + " HTTP/1.1\r\nHost: x\r\nContent-Type: " + type +
         "\r\nTransfer-Encoding: chunked\r\n\r\n";
}
std::string chunk(const std::string& bytes) {
  char size[16];
  std::snprintf(size, sizeof size, "%zx\r\n", bytes.size());
  return size + bytes + "\r\n";
}

TEST_F(ServerLimits, AChunkedBodyIsCutOffWhenItPassesTheLimit) {
  // A sender that would go on for 100 MB: the answer comes while it is still sending.
  RawConnection raw(server_->port());
  ASSERT_TRUE(raw.send(chunked_head("/v1/segment", "model/stl")));
  std::atomic<size_t> sent{0};
  std::atomic<bool> stop{false};
  auto sender = std::async(std::launch::async, [&] {
    const std::string c = chunk(std::string(64 << 10, 'x'));
    while (!stop && sent < 50 * kLimit && raw.send(c)) sent += c.size();
  });
  const auto t = Clock::now();
  const std::string response = raw.receive_all(10);
  stop = true;
  sender.get();
  EXPECT_EQ(status_of(response), 413) << response.substr(0, 300);
  EXPECT_NE(body_of(response).find("--max-body-bytes"), std::string::npos);
  EXPECT_LT(seconds_since(t), 5.0);
  EXPECT_LT(sent.load(), 10 * kLimit);  // cut off, not read to the end
  // Chunked under the limit is fine, in chunks of any size.
  const std::string stl = testing::binary_stl(testing::tiny_box());
  size_t offset = 0;
  auto small = client_->Post(
      "/v1/segment",
      [&](size_t, httplib::DataSink& sink) {
        if (offset >= stl.size()) {
          sink.done();
          return true;
        }
        const size_t n = std::min<size_t>(100, stl.size() - offset);
        offset += n;
        return sink.write(stl.data() + offset - n, n);
      },
      "model/stl");
  ASSERT_TRUE(small);
  EXPECT_EQ(small->status, 200) << small->body;
  expect_alive();
}

TEST_F(ServerLimits, CompressedBodiesAreRefused) {
  for (const char* encoding : {"gzip", "br", "deflate"}) {
    httplib::Headers h = {{"Content-Encoding", encoding}};
    auto r = client_->Post("/v1/plan", h, std::string(100, '\x1f'), "application/json");
    expect_problem(r, 415, "Content-Encoding", encoding);
  }
  // And a gzip body sent the way httplib's client compresses (chunked + gzip).
  httplib::Client gz("127.0.0.1", server_->port());
  gz.set_compress(true);
  auto r = gz.Post("/v1/segment", std::string(500000, 'a'), "model/stl");
  expect_problem(r, 415, "Content-Encoding", "client compression");
  expect_alive();
}

TEST_F(ServerLimits, ANineHundredMegabyteBodyAnnouncedButNotSentIsRefusedAtOnce) {
  RawConnection raw(server_->port());
  const auto t = Clock::now();
  ASSERT_TRUE(
      raw.send("POST /v1/plan HTTP/1.1\r\nHost: x\r\nContent-Type: model/stl\r\nContent-Length: "
               "943718400\r\n\r\n"));
  const std::string response = raw.receive_all(5);
  EXPECT_EQ(status_of(response), 413) << response;
  EXPECT_TRUE(raw.closed());
  EXPECT_LT(seconds_since(t), 2.5);
  EXPECT_LT(server_->peak_rss_bytes(), size_t{200} << 20);
  expect_alive();
}

TEST_F(ServerLimits, HostileJsonIsABadRequest) {
  const std::string id(64, 'a');
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  expect_problem(post_json_text("/v1/plan", deep), 400, "nested deeper", "deep arrays");
  std::string deep_objects;
  for (int i = 0; i < 50000; ++i) deep_objects += "{\"a\":";
  deep_objects += "1" + std::string(50000, '}');
  expect_problem(post_json_text("/v1/plan", deep_objects), 400, "nested deeper", "deep objects");
  expect_problem(
      post_json_text("/v1/plan", "{\"mesh_id\": \"" + id + "\", \"gripper\": {\"friction\": NaN}}"),
      400, "not valid JSON", "NaN");
  expect_problem(post_json_text("/v1/plan", "{\"mesh_id\": \"" + id +
                                                "\", \"gripper\": {\"friction\": 1e999}}"),
                 400, "number overflow", "1e999");
  expect_problem(
      post_json_text("/v1/plan", "{\"mesh_id\": \"" + id + "\", \"max_grasps\": \"ten\"}"), 400,
      "max_grasps", "a string for a number");
  expect_problem(post_json_text("/v1/plan", "{\"mesh_id\": \"" + id + "\", \"max_grasps\": 0}"),
                 400, "max_grasps", "out of range");
  expect_problem(post_json_text("/v1/plan", "{\"mesh_id\": \"" + id + "\", \"gripper\": [1, 2]}"),
                 400, "gripper", "an array for an object");
  expect_problem(
      post_json_text("/v1/plan", "{\"mesh_id\": \"" + id + "\", \"levels\": [0.001, -1]}"), 400,
      "levels[1]", "a negative level");
  expect_problem(post_json_text("/v1/plan", "{\"mesh_id\": \"" + id + "\", \"max_grasp\": 3}"), 400,
                 "unknown field", "a misspelt field");
  expect_problem(post_json_text("/v1/plan", "{\"mesh_id\": 42}"), 400, "mesh_id",
                 "a number for the id");
  expect_problem(post_json_text("/v1/plan", "[1, 2, 3]"), 400, "object", "not an object");
  expect_problem(post_json_text("/v1/plan", "{\"mesh_id\": \"" + id + "\""), 400, "not valid JSON",
                 "truncated");
  expect_problem(post_json_text("/v1/plan", ""), 400, "not valid JSON", "empty");
  expect_problem(post_json_text("/v1/plan", "{}"), 400, "mesh", "no mesh");
  std::string many = "[";
  for (int i = 0; i < 200000; ++i) many += "0,";
  many += "0]";
  expect_problem(post_json_text("/v1/plan", many), 400, "more than 100000 values",
                 "too many values");
  // Mesh arrays: rows of three, integers for faces, all named by their index.
  expect_problem(
      post_json_text("/v1/segment",
                     R"({"mesh": {"vertices": [[0,0,0],[1,0,0],[0,1]], "faces": [[0,1,2]]}})"),
      400, "mesh.vertices[2]", "a short row");
  expect_problem(
      post_json_text("/v1/segment",
                     R"({"mesh": {"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,2.5]]}})"),
      400, "mesh.faces[0][2]", "a fractional index");
  expect_problem(
      post_json_text("/v1/segment",
                     R"({"mesh": {"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,7]]}})"),
      422, "refers to vertex 7", "an index out of range");
  expect_alive();
}

TEST_F(ServerLimits, BadBase64IsABadRequest) {
  const std::string stl = testing::binary_stl(testing::tiny_box());
  const std::string good = api::encode_base64(stl);
  auto body = [](const std::string& data) {
    return Json({{"mesh", {{"format", "stl"}, {"data", data}}}}).dump();
  };
  ASSERT_EQ(post_json_text("/v1/segment", body(good))->status, 200);
  std::string url_safe = good;
  for (char& ch : url_safe) ch = ch == '+' ? '-' : ch == '/' ? '_' : ch;
  ASSERT_NE(url_safe, good);
  std::string broken = good;
  broken.insert(76, "\n");
  std::string unpadded = api::encode_base64(stl.substr(0, stl.size() - 1));
  while (!unpadded.empty() && unpadded.back() == '=') unpadded.pop_back();
  std::string star = good;
  star[10] = '*';
  for (const auto& [data, why] :
       std::vector<std::pair<std::string, std::string>>{{url_safe, "URL-safe"},
                                                        {broken, "whitespace"},
                                                        {unpadded, "multiple of 4"},
                                                        {star, "'*'"},
                                                        {"QQ=A", "padding"}})
    expect_problem(post_json_text("/v1/segment", body(data)), 400, why, why);
  expect_problem(
      post_json_text("/v1/segment", Json({{"mesh", {{"format", "stl"}, {"data", 17}}}}).dump()),
      400, "mesh.data", "data not a string");
  expect_problem(
      post_json_text("/v1/segment", Json({{"mesh", {{"format", "3ds"}, {"data", good}}}}).dump()),
      415, "3ds", "unknown format");
  expect_alive();
}

TEST_F(ServerLimits, WrongContentTypesMethodsAndRoutes) {
  expect_problem(client_->Post("/v1/plan", "{}", "text/plain"), 415, "Content-Type", "text/plain");
  expect_problem(client_->Post("/v1/plan", "{}", "application/x-www-form-urlencoded"), 415,
                 "Content-Type", "a form");
  expect_problem(client_->Post("/v1/score", testing::binary_stl(testing::tiny_box()), "model/stl"),
                 415, "grasp", "a raw mesh to score");
  expect_problem(client_->Post("/v1/plan?max_grasps=3", "{}", "application/json"), 400,
                 "query parameters", "query with JSON");
  expect_problem(client_->Post("/v1/plan?maxgrasps=3", "x", "model/stl"), 400, "maxgrasps",
                 "unknown query parameter");
  expect_problem(client_->Post("/v1/plan?format=stl", "x", "model/obj"), 400, "contradicts",
                 "format against the type");
  auto get_plan = client_->Get("/v1/plan");
  expect_problem(get_plan, 405, "GET", "GET /v1/plan");
  EXPECT_EQ(get_plan->get_header_value("Allow"), "POST");
  expect_problem(client_->Put("/v1/segment", "{}", "application/json"), 405, "PUT",
                 "PUT /v1/segment");
  expect_problem(client_->Delete("/healthz"), 405, "DELETE", "DELETE /healthz");
  expect_problem(client_->Post("/v1/meshes/" + std::string(64, 'a'), "{}", "application/json"), 405,
                 "POST", "POST on a mesh");
  expect_problem(client_->Get("/v2/plan"), 404, "no route", "unknown route");
  RawConnection raw(server_->port());
  ASSERT_TRUE(
      raw.send("POST /v1/plan HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: "
               "application/json\r\n\r\n{}"));
  EXPECT_EQ(status_of(raw.receive_all(3)), 411);
  RawConnection smuggle(server_->port());
  ASSERT_TRUE(
      smuggle.send("POST /v1/plan HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                   "Content-Length: 2\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n"));
  EXPECT_EQ(status_of(smuggle.receive_all(3)), 400);
  RawConnection garbage(server_->port());
  ASSERT_TRUE(garbage.send("HELLO\r\n\r\n"));
  const std::string bad_line = garbage.receive_all(3);
  EXPECT_EQ(status_of(bad_line), 400) << bad_line;
  EXPECT_NE(body_of(bad_line).find("\"status\":400"), std::string::npos) << bad_line;
  expect_alive();
}

// The names tools give STL and PLY files besides the registered ones (a browser on
// Windows uploads an .stl as application/vnd.ms-pki.stl; PLY has no registered type)
// are taken as those formats: the same mesh as its registered type or ?format= gives.
TEST_F(ServerLimits, StlAndPlyAreTakenUnderTheirOtherNames) {
  const testing::TinyMesh box = testing::tiny_box();
  const auto mesh_id = [&](const std::string& path, const std::string& body,
                           const std::string& type) -> std::string {
    const auto r = client_->Post(path.c_str(), body, type.c_str());
    EXPECT_TRUE(r && r->status == 200) << type << ": " << (r ? r->body : "no answer");
    return r && r->status == 200 ? json_of(r)["mesh_id"].get<std::string>() : "";
  };
  const std::string stl_id = mesh_id("/v1/segment", testing::binary_stl(box), "model/stl");
  ASSERT_FALSE(stl_id.empty());
  for (const char* type : {"application/sla", "application/vnd.ms-pki.stl", "model/x.stl-binary",
                           "Application/SLA; charset=binary"})
    EXPECT_EQ(mesh_id("/v1/segment", testing::binary_stl(box), type), stl_id) << type;
  EXPECT_EQ(mesh_id("/v1/segment", testing::ascii_stl(box), "model/x.stl-ascii"), stl_id);
  const std::string ply_id =
      mesh_id("/v1/segment?format=ply", testing::ascii_ply(box), "application/octet-stream");
  ASSERT_FALSE(ply_id.empty());
  for (const char* type : {"application/ply", "application/x-ply", "model/ply", "model/x-ply"})
    EXPECT_EQ(mesh_id("/v1/segment", testing::ascii_ply(box), type), ply_id) << type;
  EXPECT_EQ(mesh_id("/v1/segment", testing::binary_ply(box), "application/ply"), ply_id);
  // A format that says otherwise, and a type that names nothing we read.
  expect_problem(client_->Post("/v1/plan?format=stl", testing::ascii_ply(box), "application/ply"),
                 400, "contradicts", "format against an alias");
  expect_problem(client_->Post("/v1/plan", testing::binary_stl(box), "model/x-3ds"), 415,
                 "application/ply", "an unknown mesh type");
  expect_alive();
}

TEST_F(ServerLimits, OversizedHeadersAreRefused) {
  RawConnection raw(server_->port());
  std::string request = "GET /healthz HTTP/1.1\r\nHost: x\r\n";
  for (int i = 0; i < 2000; ++i)
    request += "X-Filler-" + std::to_string(i) + ": " + std::string(60, 'y') + "\r\n";
  raw.send(request + "\r\n");
  const std::string response = raw.receive_all(3);
  EXPECT_TRUE(status_of(response) == 400 || response.empty()) << response.substr(0, 200);
  expect_alive();
}

// One client trickles its request a byte at a time; the others are served meanwhile,
// and the trickler is cut off at --receive-timeout (2 s here) with 408.
TEST_F(ServerLimits, ASlowClientDoesNotStallOthers) {
  std::atomic<bool> stop{false};
  auto slow = std::async(std::launch::async, [&] {
    RawConnection raw(server_->port());
    const std::string request =
        "POST /v1/segment HTTP/1.1\r\nHost: x\r\nContent-Type: model/stl\r\nContent-Length: "
        "684\r\n\r\n" +
        testing::binary_stl(testing::tiny_box());
    const auto t = Clock::now();
    for (char ch : request) {
      if (stop || !raw.send(std::string(1, ch))) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    const std::string response = raw.receive_all(5);
    return std::make_pair(status_of(response), seconds_since(t));
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::string stl = to_binary_stl(make_sphere(0.04));
  for (int i = 0; i < 10; ++i) {
    const auto t = Clock::now();
    auto r = client_->Get("/healthz");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_LT(seconds_since(t), 0.5 * kSlack);
  }
  auto segment = client_->Post("/v1/segment", stl, "model/stl");
  ASSERT_TRUE(segment);
  EXPECT_EQ(segment->status, 200);
  const auto [status, seconds] = slow.get();
  stop = true;
  EXPECT_EQ(status, 408);
  EXPECT_GT(seconds, 1.5);
  EXPECT_LT(seconds, 4.0 * kSlack);
  expect_alive();
}

// A client that sends "Expect: 100-continue" (curl does for any body over 1 MB) gets
// "100 Continue" at once; its answer, written when the work ends, is a write of its
// own: it gets --receive-timeout to go out from then, not from the 100 Continue (a plan
// that took longer than that was dropped, the client seeing an empty reply).
TEST(ServerContinue, AnAnswerAfterA100ContinueIsSentHoweverLongTheWorkTook) {
  // Half a second to send the request in (1 s under ThreadSanitizer); the work takes
  // several times that.
  const double receive_s = 0.5 * kSlack;
  ServerProcess server(
      {"--receive-timeout", std::to_string(receive_s), "--max-body-bytes", "16000000"});
  const std::string stl = to_binary_stl(make_sphere(0.04, 20));  // ~100k faces: ~1 s of work
  ASSERT_GT(stl.size(), size_t(4) << 20);
  RawConnection raw(server.port());
  const auto start = Clock::now();
  ASSERT_TRUE(
      raw.send("POST /v1/plan HTTP/1.1\r\nHost: x\r\nContent-Type: model/stl\r\n"
               "Connection: close\r\nExpect: 100-continue\r\nContent-Length: " +
               std::to_string(stl.size()) + "\r\n\r\n"));
  const std::string interim = raw.receive_until("\r\n\r\n", receive_s);
  EXPECT_EQ(interim.rfind("HTTP/1.1 100", 0), 0u) << interim;
  // The body well inside the receive timeout, the work then outlasting it.
  std::this_thread::sleep_until(start + std::chrono::duration<double>(0.3 * receive_s));
  ASSERT_TRUE(raw.send(stl));
  const auto sent = Clock::now();
  const std::string response = raw.receive_all(60 * kSlack);
  EXPECT_GT(seconds_since(start), receive_s) << "the answer came after the receive timeout";
  EXPECT_LT(seconds_since(sent), 60 * kSlack);
  EXPECT_EQ(status_of(response), 200) << response.substr(0, 300);
  EXPECT_NE(body_of(response).find("\"grasps\""), std::string::npos);
}

// 64 keep-alive clients on 8 HTTP threads: the idle ones give their threads up to
// newcomers instead of making them wait for the keep-alive timeout.
TEST(ServerConnections, IdleKeepAliveClientsDoNotStarveNewOnes) {
  ServerProcess server({"--http-threads", "8", "--keep-alive-seconds", "30"});
  std::vector<std::unique_ptr<httplib::Client>> idle;
  for (int i = 0; i < 64; ++i) {
    idle.push_back(server.client());
    idle.back()->set_keep_alive(true);
  }
  std::vector<std::future<int>> first;
  for (auto& c : idle)
    first.push_back(std::async(std::launch::async, [&c] {
      auto r = c->Get("/healthz");
      return r ? r->status : -1;
    }));
  for (auto& f : first) EXPECT_EQ(f.get(), 200);
  // All 64 connections are now idle in keep-alive; a new client must still get in.
  for (int i = 0; i < 5; ++i) {
    const auto t = Clock::now();
    auto c = server.client(5);
    auto r = c->Get("/v1/version");
    ASSERT_TRUE(r) << httplib::to_string(r.error());
    EXPECT_EQ(r->status, 200);
    EXPECT_LT(seconds_since(t), 1.5);
  }
  // And the idle clients that were let go reconnect transparently.
  for (auto& c : idle) {
    auto r = c->Get("/healthz");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
  }
}

TEST(ServerAuth, V1RoutesNeedTheApiKeyHealthRoutesDoNot) {
  const std::string key_file = testing::write_temp_file("api.key", "s3cret-k3y-0123456789\n");
  ServerProcess server({"--api-key-file", key_file});
  auto c = server.client();
  const std::string stl = testing::binary_stl(testing::tiny_box());
  auto without = c->Get("/v1/version");
  ASSERT_TRUE(without);
  EXPECT_EQ(without->status, 401);
  EXPECT_EQ(without->get_header_value("WWW-Authenticate"), "Bearer realm=\"quadgrasp\"");
  EXPECT_EQ(without->get_header_value("Content-Type"), "application/problem+json");
  for (const char* wrong : {"Bearer s3cret-k3y-012345678", "Bearer s3cret-k3y-0123456789x",
                            "Basic czNjcmV0", "s3cret-k3y-0123456789"}) {
    auto r = c->Post("/v1/segment", {{"Authorization", wrong}}, stl, "model/stl");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 401) << wrong;
  }
  // Refused before the body is read, whatever its size.
  auto big_unauthorized = c->Post("/v1/segment", std::string(1 << 20, 'x'), "model/stl");
  ASSERT_TRUE(big_unauthorized);
  EXPECT_EQ(big_unauthorized->status, 401);
  const httplib::Headers key = {{"Authorization", "Bearer s3cret-k3y-0123456789"}};
  auto with = c->Post("/v1/segment", key, stl, "model/stl");
  ASSERT_TRUE(with);
  EXPECT_EQ(with->status, 200) << with->body;
  auto lower_scheme = c->Get("/v1/version", {{"Authorization", "bearer s3cret-k3y-0123456789"}});
  ASSERT_TRUE(lower_scheme);
  EXPECT_EQ(lower_scheme->status, 200);
  const std::string id = json_of(with)["mesh_id"];
  EXPECT_EQ(c->Get(("/v1/meshes/" + id).c_str())->status, 401);
  EXPECT_EQ(c->Get(("/v1/meshes/" + id).c_str(), key)->status, 200);
  EXPECT_EQ(c->Delete(("/v1/meshes/" + id).c_str())->status, 401);
  for (const char* open : {"/healthz", "/readyz", "/metrics", "/openapi.json"})
    EXPECT_EQ(c->Get(open)->status, 200) << open;
}

}  // namespace
}  // namespace quadgrasp
