#pragma once
// The parts of the SDK's TCPEndpointMsg.h that hal/openr uses, as declared there.
#include <antEnvMsg.h>
#include <IPAddress.h>
enum TCPEndpointError { TCP_SUCCESS = 0, TCP_FAIL = 1, TCP_CONNECTION_CLOSED = 2 };
struct TCPEndpointBaseMsg : public antEnvMsg {
  TCPEndpointError error;
};
struct TCPEndpointListenMsg : public TCPEndpointBaseMsg {
  IPAddress lAddress;
  Port lPort;
  IPAddress fAddress;
  Port fPort;
  TCPEndpointListenMsg(antModuleRef& _module, IPAddress _lAddress = 0, Port _lPort = 0, IPAddress _fAddress = 0,
                       Port _fPort = 0);
};
struct TCPEndpointSendMsg : public TCPEndpointBaseMsg {
  byte* buffer;
  int size;
  short queueNr;
  TCPEndpointSendMsg(antModuleRef& _module, byte* _buffer, int _size, short _queueNr = 0);
};
struct TCPEndpointReceiveMsg : public TCPEndpointBaseMsg {
  byte* buffer;
  int sizeMin;
  int sizeMax;
  short queueNr;
  TCPEndpointReceiveMsg(antModuleRef& _module, byte* _buffer, int _sizeMin, int _sizeMax, short _queueNr = 0);
};
struct TCPEndpointCloseMsg : public TCPEndpointBaseMsg {
  bool abort;
  bool linger;
  int lingerTime;
  short queueNr;
  TCPEndpointCloseMsg(antModuleRef& _module, bool _linger = false, int _lingerTime = 0, bool _abort = false,
                      short _queueNr = -100);
};
