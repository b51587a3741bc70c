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

// The transfer function's nodes and the psi table (vtkHexVolumeNumerics.glsl reads them
// through HV_TF_FLOAT and HV_PSI_ENTRY): through buffer textures over their storage
// buffers where they fit one (HV_TABLE_TEXTURES, vtkHexVolumeRayCastPasses::
// TablesFitTextures), as the mesh arrays of one block (docs/hexahedral-ray-casting.md,
// section 10).
#if HV_TABLE_TEXTURES
uniform samplerBuffer TFNodesTexture;  // r32f
uniform samplerBuffer PsiTableTexture; // r32f
#define HV_TF_FLOAT(k) texelFetch(TFNodesTexture, k).x
#define HV_PSI_ENTRY(k) texelFetch(PsiTableTexture, k).x
#else
layout(std430, binding = HV_TRANSFER_FUNCTION_BINDING) readonly buffer TransferFunctionBuffer { float TFNodes[]; };
layout(std430, binding = HV_PSI_BINDING) readonly buffer PsiBuffer { float PsiTable[]; };
#endif
