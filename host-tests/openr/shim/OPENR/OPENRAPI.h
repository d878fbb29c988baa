#pragma once
#include <OPENR/ODataFormats.h>
struct SystemTime { longword seconds; longword useconds; };
namespace OPENR {
OStatus OpenPrimitive(const char* locator, OPrimitiveID* id);
OStatus NewCommandVectorData(size_t numCommands, MemoryRegionID* memID, OCommandVectorData** baseAddr);
OStatus GetTime(SystemTime* time);
}
