#pragma once
// Stand-ins for the SDK's macros: they only touch what the real ones use
// (the subject[]/observer[] arrays and def.h's counts).
#define NEW_ALL_SUBJECT_AND_OBSERVER \
  for (int i_ = 0; i_ < numOfSubject; ++i_) subject[i_] = new OSubject; \
  for (int i_ = 0; i_ < numOfObserver; ++i_) observer[i_] = new OObserver
#define DELETE_ALL_SUBJECT_AND_OBSERVER \
  for (int i_ = 0; i_ < numOfSubject; ++i_) delete subject[i_]; \
  for (int i_ = 0; i_ < numOfObserver; ++i_) delete observer[i_]
#define REGISTER_ALL_ENTRY ((void)myOID_)
#define SET_ALL_READY_AND_NOTIFY_ENTRY ((void)0)
#define ENABLE_ALL_SUBJECT ((void)subject[0])
#define DISABLE_ALL_SUBJECT ((void)subject[0])
#define ASSERT_READY_TO_ALL_OBSERVER \
  for (int i_ = 0; i_ < numOfObserver; ++i_) observer[i_]->AssertReady()
#define DEASSERT_READY_TO_ALL_OBSERVER \
  for (int i_ = 0; i_ < numOfObserver; ++i_) observer[i_]->DeassertReady()
