// SPDX-License-Identifier: LGPL-3.0-or-later
#include "Draco_peer.h"

#include "Command_line.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <stdexcept>

Draco_result draco_round_trip(const CGAL::Isosurface_compression::Triangle_soup& ref, int bits) {
  draco::Mesh dm;
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false,
          sizeof(float) * 3, 0);
  const int att = dm.AddAttribute(ga, true, std::uint32_t(ref.points.size()));
  dm.set_num_points(std::uint32_t(ref.points.size()));
  for (std::size_t i = 0; i < ref.points.size(); ++i) {
    const float p[3] = {float(ref.points[i][0]), float(ref.points[i][1]), float(ref.points[i][2])};
    dm.attribute(att)->SetAttributeValue(draco::AttributeValueIndex(std::uint32_t(i)), p);
  }
  for (const auto& t : ref.triangles)
    dm.AddFace({{draco::PointIndex(t[0]), draco::PointIndex(t[1]), draco::PointIndex(t[2])}});
  Draco_result out;
  command_line::Stopwatch enc_watch;
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
  encoder.SetSpeedOptions(0, 0);
  draco::EncoderBuffer buffer;
  if (!encoder.EncodeMeshToBuffer(dm, &buffer).ok()) throw std::runtime_error("Draco encoding failed");
  out.encode_seconds = enc_watch.seconds();
  out.bytes = buffer.size();
  command_line::Stopwatch dec_watch;
  draco::DecoderBuffer in;
  in.Init(buffer.data(), buffer.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  if (!decoded.ok()) throw std::runtime_error("Draco decoding failed");
  out.decode_seconds = dec_watch.seconds();
  const std::unique_ptr<draco::Mesh> m = std::move(decoded).value();
  const draco::PointAttribute* pa = m->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  out.decoded.points.resize(m->num_points());
  for (std::uint32_t i = 0; i < m->num_points(); ++i) {
    float p[3];
    pa->GetMappedValue(draco::PointIndex(i), p);
    out.decoded.points[i] = {{p[0], p[1], p[2]}};
  }
  for (std::uint32_t f = 0; f < m->num_faces(); ++f) {
    const auto& face = m->face(draco::FaceIndex(f));
    out.decoded.triangles.push_back({{face[0].value(), face[1].value(), face[2].value()}});
  }
  return out;
}
