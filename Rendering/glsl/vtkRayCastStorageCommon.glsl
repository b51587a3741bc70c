// Mesh arrays split over several storage blocks (vtkHexVolumeRayCastPasses::
// UploadMeshArray): an array larger than one block may be (GL_MAX_SHADER_STORAGE_BLOCK_SIZE,
// or the mapper's MaximumBufferSize) is K blocks of RECORDS records each (both constants
// of the shader variant: the division compiles to a multiplication), declared as an
// array of K blocks. GLSL lets an array of storage blocks be indexed only by a
// dynamically uniform expression, and the block of a record differs from ray to ray: so
// the record's block is compared with a loop counter (the same in every invocation),
// and the loads are written between HV_SPLIT_BEGIN and HV_SPLIT_END, with the block
// `blocks[hvK]` and the record's first word `hvOffset` (records of `words` words).
// Single-block arrays do not use these: their loads are plain indexing.
#define HV_SPLIT_BEGIN(count, perBlock, words, record) \
  { \
    uint hvBlock = (record) / uint(perBlock); \
    uint hvOffset = ((record) - hvBlock * uint(perBlock)) * (words); \
    for (int hvK = 0; hvK < (count); ++hvK) \
    { \
      if (uint(hvK) == hvBlock) \
      {
#define HV_SPLIT_END \
      } \
    } \
  }
