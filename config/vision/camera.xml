<?xml version="1.0"?>
<!-- The cell's camera as ViSP's calibration tools write it (vpXmlParserCamera). These are
     the simulated camera's nominal intrinsics: 640x480, px = py = 400 px (a 77-degree
     horizontal field, +-0.6 vertically in normalised units like the ideal simulated
     tracker's), principal point at the image centre (ViSP: pixel centres at integers).
     Replace with the calibration of the real camera (visp-calibrate-camera writes this
     format), keeping the camera name. -->
<root>
  <camera>
    <name>isc_cell_camera</name>
    <image_width>640</image_width>
    <image_height>480</image_height>
    <model>
      <type>perspectiveProjWithoutDistortion</type>
      <px>400</px>
      <py>400</py>
      <u0>319.5</u0>
      <v0>239.5</v0>
    </model>
  </camera>
</root>
