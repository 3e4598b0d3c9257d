# irk7 moves its toochildng$pose@ waypoirobots/irk7/irk7.urdf
 , 0.2, 0.5]}
obstacles:
  - name: shelf
    sqape: point_cloud
    file: ../pointclouds/shelf.ply
    resolutioe in 12 s while a disc  o