#pragma once

// A client of the Foxglove WebSocket protocol (foxglove.websocket.v1) for
// the tests of the live view: one Boost.Beast WebSocket on 127.0.0.1, read
// synchronously, and the little-endian fields of its binary messages.
//
// Thread safety: one thread uses a client at a time.

#include <cstddef>
#include <cstdint>
#include <string>

#include <gtest/gtest.h>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

namespace HAMMER {
namespace testing {

/** The protocol's name, as the client asks for it. */
constexpr const char* kFoxgloveSubprotocol = "foxglove.websocket.v1";

class FoxgloveClient {
 public:
  /** Connects to 127.0.0.1:@p port asking for @p subprotocol (none if null); handshakeError() says how it
   * went. */
  explicit FoxgloveClient(unsigned short port, const char* subprotocol = kFoxgloveSubprotocol) : ws_(io_) {
    boost::asio::ip::tcp::resolver resolver(io_);
    boost::asio::connect(ws_.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
    if (subprotocol != nullptr) {
      ws_.set_option(boost::beast::websocket::stream_base::decorator(
          [subprotocol](boost::beast::websocket::request_type& request) {
            request.set(boost::beast::http::field::sec_websocket_protocol, subprotocol);
          }));
    }
    ws_.handshake(response_, "127.0.0.1", "/", error_);
  }

  const boost::beast::error_code& handshakeError() const { return error_; }
  const boost::beast::websocket::response_type& response() const { return response_; }

  /**
   * The next message: text (JSON) or binary.
   * @throws boost::system::system_error once the connection is closed or lost
   */
  std::string read(bool& text) {
    boost::beast::flat_buffer buffer;
    ws_.read(buffer);
    text = ws_.got_text();
    return boost::beast::buffers_to_string(buffer.data());
  }
  /** The next message, which must be text, parsed. */
  nlohmann::json readJson() {
    bool text = false;
    const std::string m = read(text);
    EXPECT_TRUE(text) << "expected a text message, got " << m.size() << " binary bytes";
    return nlohmann::json::parse(m);
  }
  void send(const std::string& text) {
    ws_.text(true);
    ws_.write(boost::asio::buffer(text));
  }
  void sendBinary(const std::string& bytes) {
    ws_.binary(true);
    ws_.write(boost::asio::buffer(bytes));
  }
  void subscribe(std::uint32_t id, std::uint32_t channel) {
    send(nlohmann::json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel}}}}}
             .dump());
  }
  /**
   * The server answers requests in order: a subscription to a channel that
   * does not exist answers (a status) after everything sent before it was
   * processed.
   */
  nlohmann::json barrier() {
    subscribe(4000000000u, 4000000000u);
    return readJson();
  }
  boost::asio::ip::tcp::socket& socket() { return ws_.next_layer(); }

 private:
  boost::asio::io_context io_;
  boost::beast::websocket::stream<boost::asio::ip::tcp::socket> ws_;
  boost::beast::websocket::response_type response_;
  boost::beast::error_code error_;
};

/** The unsigned little-endian integer of @p size bytes at @p at of @p bytes (messageData's fields). */
inline std::uint64_t littleEndian(const std::string& bytes, std::size_t at, int size) {
  std::uint64_t v = 0;
  for (int i = size - 1; i >= 0; --i)
    v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  return v;
}

}  // namespace testing
}  // namespace HAMMER
