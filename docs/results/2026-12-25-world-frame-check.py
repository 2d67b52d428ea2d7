import nrrd, SimpleITK as sitk, numpy as np, sys
for f in ['head_u8.nii.gz','back.nii.gz','head_ras.nrrd','back_ras.nrrd','head_lps.nrrd','back_lps.nrrd','back_f.nrrd']:
    try:
        im=sitk.ReadImage(f)
        print(f"SimpleITK {f}: size {im.GetSize()} origin {tuple(round(x,4) for x in im.GetOrigin())} spacing {tuple(round(x,6) for x in im.GetSpacing())} direction {tuple(round(x,4) for x in im.GetDirection())} pixel {im.GetPixelIDTypeAsString()}")
    except Exception as e:
        print(f"SimpleITK {f}: ERROR {str(e).strip().splitlines()[-1][:200]}")
    if f.endswith('.nrrd'):
        try:
            d,h=nrrd.read(f)
            print(f"pynrrd {f}: {d.dtype} {d.shape} space {h.get('space')} origin {h.get('space origin')} directions {np.round(h.get('space directions'),6).tolist()} encoding {h.get('encoding')}")
        except Exception as e:
            print(f"pynrrd {f}: ERROR {e}")
# physical-space comparison as ITK does it
a=sitk.ReadImage('head_u8.nii.gz', sitk.sitkFloat32)
for f in ['back.nii.gz','back_ras.nrrd','back_lps.nrrd','back_f.nrrd']:
    b=sitk.ReadImage(f, sitk.sitkFloat32)
    r=sitk.Resample(b, a, sitk.Transform(), sitk.sitkNearestNeighbor, 0.0)
    x=sitk.GetArrayFromImage(a); y=sitk.GetArrayFromImage(r)
    print(f"ITK physical space, {f} resampled onto head_u8.nii.gz: RMSE {np.sqrt(np.mean((x-y)**2)):.3f}")
