#include "hal/openr/port_bridge.h"

#include <OPENR/OPENRAPI.h>
#include <OPENR/OSyslog.h>

#include <cstring>

namespace hakobu::openr {

PortBridge::Kind PortBridge::kindOf(const hal::Port& p) {
  if (std::strcmp(p.type(), "OFbkImageVectorData") == 0) return Kind::kImage;
  if (std::strcmp(p.type(), "OSensorFrameVectorData") == 0) return Kind::kSensor;
  if (std::strcmp(p.type(), "OCommandVectorData") == 0) return Kind::kEffector;
  return Kind::kPlain;
}

bool PortBridge::bind(OSubject** subjects, int num_subjects, OObserver** observers, int num_observers) {
  subjects_ = subjects;
  observers_ = observers;
  num_subjects_ = 0;
  num_observers_ = 0;
  for (std::size_t i = 0; i < object_.numPorts(); ++i) {
    hal::Port& p = object_.port(i);
    if (p.kind() == hal::Port::Kind::kSubject && num_subjects_ < kMaxPorts) {
      subject_ports_[num_subjects_++] = static_cast<hal::SubjectBase*>(&p);
    } else if (p.kind() == hal::Port::Kind::kObserver && num_observers_ < kMaxPorts) {
      observer_ports_[num_observers_++] = static_cast<hal::ObserverBase*>(&p);
    }
  }
  if (num_subjects_ != num_subjects || num_observers_ != num_observers) {
    OSYSLOG1((osyslogERROR, "%s: %d subjects and %d observers in the object, %d and %d in stub.cfg",
              object_.name(), num_subjects_, num_observers_, num_subjects, num_observers));
    return false;
  }
  bool needs_joints = false;
  for (int i = 0; i < num_subjects_; ++i) {
    subject_ports_[i]->bind(this);
    needs_joints = needs_joints || kindOf(*subject_ports_[i]) != Kind::kPlain;
  }
  for (int i = 0; i < num_observers_; ++i) {
    observer_ports_[i]->bind(this);
    needs_joints = needs_joints || kindOf(*observer_ports_[i]) == Kind::kSensor;
  }
  return !needs_joints || openJoints();
}

bool PortBridge::openJoints() {
  for (int j = 0; j < static_cast<int>(ers7::kNumJoints); ++j) {
    if (OPENR::OpenPrimitive(ers7::kJoints[j].primitive, &joint_ids_[j]) != oSUCCESS) {
      OSYSLOG1((osyslogERROR, "%s: OpenPrimitive(%s) failed", object_.name(), ers7::kJoints[j].primitive));
      return false;
    }
  }
  joints_open_ = true;
  return true;
}

void PortBridge::notify(int index, const ONotifyEvent& event) {
  if (index < 0 || index >= num_observers_) return;
  hal::ObserverBase& port = *observer_ports_[index];
  ++port.counters().sent;
  switch (kindOf(port)) {
    case Kind::kImage:
      toCameraFrame(reinterpret_cast<OFbkImageVectorData*>(const_cast<void*>(event.Data(0))));
      port.deliver(&frame_);
      break;
    case Kind::kSensor:
      toSensorFrame(reinterpret_cast<OSensorFrameVectorData*>(const_cast<void*>(event.Data(0))));
      port.deliver(&sensor_);
      break;
    case Kind::kPlain:
    case Kind::kEffector:
      port.deliver(event.Data(0));   // the message's own bytes, as sent by publish()
      break;
  }
}

void PortBridge::ready(int index, const OReadyEvent& event) {
  if (index < 0 || index >= num_subjects_ || !event.IsAssert()) return;
  subject_ports_[index]->ready();
}

void PortBridge::assertReady(hal::Port& observer) {
  for (int i = 0; i < num_observers_; ++i)
    if (observer_ports_[i] == &observer) observers_[i]->AssertReady();
}

bool PortBridge::publish(hal::Port& from, const void* data, std::size_t size) {
  for (int i = 0; i < num_subjects_; ++i) {
    if (subject_ports_[i] != &from) continue;
    if (kindOf(from) == Kind::kEffector)
      return size == sizeof(msg::EffectorCommand) && publishEffector(i, *static_cast<const msg::EffectorCommand*>(data));
    // OPEN-R copies the bytes into shared memory for the observers.
    subjects_[i]->SetData(data, size);
    subjects_[i]->NotifyObservers();
    return true;
  }
  return false;
}

void PortBridge::toCameraFrame(OFbkImageVectorData* v) {
  OFbkImageInfo* info = v->GetInfo(ofbkimageLAYER_H);
  const byte* base = v->GetData(ofbkimageLAYER_H);
  frame_.frame_number = info->frameNumber;
  frame_.timestamp_us = 0;   // OPEN-R gives no exposure time: the vision object uses frame numbers
  const int width = static_cast<int>(info->width) < ers7::kImageWidth ? static_cast<int>(info->width) : ers7::kImageWidth;
  const int height = static_cast<int>(info->height) < ers7::kImageHeight ? static_cast<int>(info->height) : ers7::kImageHeight;
  // A layer-H row: six bands of `width` bytes (Y_LL, Cr, Cb, Y_LH, Y_HL,
  // Y_HH), the next row (width + skip) bytes on: the same order as ours.
  const int row = static_cast<int>(info->width + info->skip);
  for (int y = 0; y < height; ++y)
    for (int b = 0; b < ers7::kNumBands; ++b)
      std::memcpy(frame_.band(b, y), base + y * row + b * static_cast<int>(info->width), static_cast<std::size_t>(width));
}

void PortBridge::toSensorFrame(OSensorFrameVectorData* v) {
  if (!sensor_map_ready_) {
    for (int j = 0; j < static_cast<int>(ers7::kNumJoints); ++j) {
      sensor_index_[j] = -1;
      for (int i = 0; i < static_cast<int>(v->vectorInfo.numData); ++i)
        if (v->GetInfo(i)->primitiveID == joint_ids_[j]) sensor_index_[j] = i;
    }
    sensor_map_ready_ = true;
  }
  std::memset(&sensor_, 0, sizeof sensor_);
  for (int j = 0; j < static_cast<int>(ers7::kNumJoints); ++j) {
    const int i = sensor_index_[j];
    if (i < 0) continue;
    OSensorFrameInfo* info = v->GetInfo(i);
    OSensorFrameData* data = v->GetData(i);
    const int frames = static_cast<int>(info->numFrames) < static_cast<int>(ers7::kFramesPerSensorMessage)
                           ? static_cast<int>(info->numFrames)
                           : static_cast<int>(ers7::kFramesPerSensorMessage);
    sensor_.frame_number = info->frameNumber;
    sensor_.num_frames = static_cast<std::uint32_t>(frames);
    for (int f = 0; f < frames; ++f) sensor_.joint_urad[f][j] = data->frame[f].value;   // micro-radians
  }
  sensor_.timestamp_us = static_cast<std::uint64_t>(sensor_.frame_number) * ers7::kMotionFramePeriodUs;
}

bool PortBridge::publishEffector(int index, const msg::EffectorCommand& c) {
  if (!joints_open_ || c.num_frames == 0 || c.num_frames > ers7::kMaxFramesPerEffectorMessage) return false;
  RCRegion*& region = effector_regions_[next_region_];
  next_region_ = (next_region_ + 1) % kEffectorRegions;
  if (!region) {
    MemoryRegionID id;
    OCommandVectorData* cmd = nullptr;
    if (OPENR::NewCommandVectorData(ers7::kNumJoints, &id, &cmd) != oSUCCESS) return false;
    region = new RCRegion(cmd->vectorInfo.memRegionID, cmd->vectorInfo.offset,
                          reinterpret_cast<void*>(cmd), cmd->vectorInfo.totalSize);
  }
  if (region->NumberOfReference() > 1) return false;   // the robot still holds this buffer: refuse, counted
  OCommandVectorData* cmd = reinterpret_cast<OCommandVectorData*>(region->Base());
  int n = 0;
  for (int j = 0; j < static_cast<int>(ers7::kNumJoints); ++j) {
    if (!(c.joint_mask & (1u << j))) continue;
    OCommandInfo* info = cmd->GetInfo(n);
    info->Set(odataJOINT_COMMAND2, joint_ids_[j], c.num_frames);
    OCommandData* data = cmd->GetData(n);
    for (std::uint32_t f = 0; f < c.num_frames; ++f) data->value[f].value = c.joint_urad[f][j];
    ++n;
  }
  cmd->SetNumData(static_cast<size_t>(n));
  subjects_[index]->SetData(region);
  subjects_[index]->NotifyObservers();
  return true;
}

}  // namespace hakobu::openr
