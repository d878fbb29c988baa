// The boundary between the console's command language and the byte stream
// that carries it (a TCP server on the host, the ANT TCP library on the
// robot).  The transport owns the connections; the console owns sessions.
//
//   transport                          console (Sessions)
//   accept  ----------------------->   open()      -> session id or -1 (full)
//   bytes   ----------------------->   receive(id, bytes)
//   peer gone --------------------->   close(id)
//           <-----------------------   Output::write(id, text) / hangUp(id)
#pragma once

#include <cstddef>
#include <cstdint>

namespace hakobu::console {

// Implemented by the transport.  Calls come from inside Sessions' functions
// (and from the console object's message handlers, for asynchronous events).
class Output {
 public:
  virtual ~Output() = default;
  // Queues text for the session's peer; false if the transport had to drop it.
  virtual bool write(int session, const char* text, std::size_t size) = 0;
  // Ends the connection once queued text is sent (the session is closed).
  virtual void hangUp(int session) = 0;
};

// Implemented by the console.
class Sessions {
 public:
  virtual ~Sessions() = default;
  virtual void setOutput(Output* out) = 0;
  // A new connection: its session id, or -1 when every session is in use.
  virtual int open() = 0;
  virtual void receive(int session, const std::uint8_t* data, std::size_t size) = 0;
  // The peer went away (possibly mid-line): forget the session.
  virtual void close(int session) = 0;
};

}  // namespace hakobu::console
