#pragma once
#include <antEnvMsg.h>
#include <antSharedBuffer.h>
#include <EndpointTypes.h>
struct antEnvCreateEndpointMsg : antEnvMsg {
  antError error;
  antModuleRef moduleRef;
  antEnvCreateEndpointMsg(int type, int bufferSize);
};
struct antEnvCreateSharedBufferMsg : antEnvMsg {
  antError error;
  antSharedBuffer buffer;
  explicit antEnvCreateSharedBufferMsg(int size);
};
