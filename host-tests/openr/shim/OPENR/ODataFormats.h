#pragma once
#include <OPENR/OObject.h>
#include <OPENR/RCRegion.h>
typedef longword OPrimitiveID;
enum ODataType { odataJOINT_COMMAND2 = 5 };
const int ofbkimageLAYER_H = 0;
const int ocommandMAX_FRAMES = 16;
const int osensorframeMAX_FRAMES = 4;
struct OVectorInfo {
  longword numData;
  longword maxNumData;
  MemoryRegionID memRegionID;
  size_t offset;
  size_t totalSize;
};
struct OFbkImageInfo {
  longword frameNumber;
  longword width;
  longword height;
  longword skip;
};
struct OFbkImageVectorData {
  OVectorInfo vectorInfo;
  OFbkImageInfo* GetInfo(int index);
  byte* GetData(int index);
};
struct OJointValue { slongword value; };
struct OSensorFrameInfo {
  OPrimitiveID primitiveID;
  longword frameNumber;
  longword numFrames;
};
struct OSensorFrameData { OJointValue frame[osensorframeMAX_FRAMES]; };
struct OSensorFrameVectorData {
  OVectorInfo vectorInfo;
  OSensorFrameInfo* GetInfo(int index);
  OSensorFrameData* GetData(int index);
};
struct OJointCommandValue2 { slongword value; };
struct OCommandInfo { void Set(ODataType type, OPrimitiveID id, size_t numFrames); };
struct OCommandData { OJointCommandValue2 value[ocommandMAX_FRAMES]; };
struct OCommandVectorData {
  OVectorInfo vectorInfo;
  void SetNumData(size_t n);
  OCommandInfo* GetInfo(int index);
  OCommandData* GetData(int index);
};
