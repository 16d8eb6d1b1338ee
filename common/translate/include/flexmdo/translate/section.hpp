#pragma once
// section.idl: the section sizer's request (a SectionJob) and its reply
// (the design of a section loop). One to_idl / from_idl per type; the
// field-by-field tests are common/translate/tests.
#include "flexmdo/section/section_sizing.hpp"
#include "flexmdo/translate/idl.hpp"

#include "sectionPubSubTypes.h"

#include <string>

namespace flexmdo::translate {

flexmdo::FrameModel to_idl(section::FrameModel model);
section::FrameModel from_idl(flexmdo::FrameModel model, const std::string& where = "frame_model");
flexmdo::SectionRequest to_idl(const section::SectionJob& job);
/// Throws InvalidInput prefixed "SectionRequest: " naming the member.
section::SectionJob from_idl(const flexmdo::SectionRequest& request);
/// The reply of a loop (status left to the caller).
flexmdo::SectionDesign to_idl(const section::SectionLoopResult& result);

}  // namespace flexmdo::translate
